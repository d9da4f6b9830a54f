#include "http_study_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "http_status.hpp"
#include "translate.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::server {

namespace {

constexpr const char* kInput = "input";
constexpr const char* kOutput = "output";
constexpr const char* kError = "error";
constexpr double kInfinity = std::numeric_limits<double>::infinity();

HttpError badQuery(const std::string& parameter, const std::string& message) {
  return HttpError(400, "INVALID_ARGUMENT", message, parameter);
}

std::size_t columnOf(const StudyTable& table, const std::string& name, const std::string& parameter) {
  for (std::size_t c = 0; c < table.columns.size(); ++c)
    if (table.columns[c].name == name) return c;
  std::string names;
  for (const auto& c : table.columns) names += (names.empty() ? "" : ", ") + c.name;
  throw badQuery(parameter, parameter + ": the study of job " + table.job_id + " has no column '" + name + "' (it has " +
                                names + ")");
}

// A bound of a filter: empty = open.
double boundOf(const std::string& text, double open, const std::string& filter) {
  if (text.empty()) return open;
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && !std::isnan(v)) return v;
  } catch (...) {
  }
  throw badQuery("filter", "filter '" + filter + "': the bound '" + text + "' is no number (COL:LO:HI, LO or HI may be empty)");
}

TableFilter filterOf(const StudyTable& table, const std::string& text) {
  const auto last = text.rfind(':');
  const auto middle = last == std::string::npos || last == 0 ? std::string::npos : text.rfind(':', last - 1);
  if (middle == std::string::npos)
    throw badQuery("filter", "filter '" + text + "' is not COL:LO:HI (LO or HI may be empty)");
  TableFilter f;
  f.column = columnOf(table, text.substr(0, middle), "filter");
  if (f.column >= table.numbers.size())
    throw badQuery("filter", "filter '" + text + "': the error column holds text; choose failed rows with failed=include|exclude|only");
  f.lower = boundOf(text.substr(middle + 1, last - middle - 1), -kInfinity, text);
  f.upper = boundOf(text.substr(last + 1), kInfinity, text);
  if (f.lower > f.upper) throw badQuery("filter", "filter '" + text + "': LO <= HI");
  return f;
}

bool matches(const StudyTable& table, const TableQuery& q, std::size_t row) {
  if (q.failed == FailedRows::kExclude && table.failed(row)) return false;
  if (q.failed == FailedRows::kOnly && !table.failed(row)) return false;
  for (const TableFilter& f : q.filters) {
    const double v = table.numbers[f.column][row];
    if (!(v >= f.lower && v <= f.upper)) return false;  // a missing value (NaN) matches no filter
  }
  return true;
}

}  // namespace

std::size_t StudyTable::bytes() const {
  std::size_t n = sizeof(StudyTable) + job_id.size();
  for (const auto& c : columns) n += sizeof(TableColumn) + c.name.size() + c.unit.size() + c.role.size();
  for (const auto& v : numbers) n += sizeof(v) + v.capacity() * sizeof(double);
  for (const auto& e : errors) n += sizeof(e) + (e.capacity() > sizeof(e) ? e.capacity() : 0);
  for (const auto& w : warnings) n += sizeof(w) + w.capacity();
  return n + failed_rows.capacity();
}

StudyTable studyTable(const std::string& job_id, const v1::StartStudyRequest& request, const v1::StudyResult& result) {
  const optimiser::StudySpec spec = toStudySpec(request);  // the names study.csv has
  StudyTable t;
  t.job_id = job_id;
  for (const auto& v : spec.variables) t.columns.push_back(TableColumn{v.name, "", kInput});
  for (CaseOutput o : spec.outputs) t.columns.push_back(TableColumn{info(o).name, info(o).unit, kOutput});
  t.columns.push_back(TableColumn{"error", "", kError});
  const std::size_t rows = static_cast<std::size_t>(result.rows_size());
  t.numbers.assign(spec.variables.size() + spec.outputs.size(), std::vector<double>(rows, std::nan("")));
  t.errors.resize(rows);
  t.failed_rows.assign(rows, 0);
  for (std::size_t r = 0; r < rows; ++r) {
    const v1::StudyRow& row = result.rows(static_cast<int>(r));
    for (std::size_t i = 0; i < spec.variables.size() && i < static_cast<std::size_t>(row.inputs_size()); ++i)
      t.numbers[i][r] = row.inputs(static_cast<int>(i));
    if (row.result().ok()) {
      for (std::size_t k = 0; k < spec.outputs.size(); ++k) {
        const auto it = row.result().values().find(info(spec.outputs[k]).name);
        if (it != row.result().values().end()) t.numbers[spec.variables.size() + k][r] = it->second;
      }
    } else {
      t.failed_rows[r] = 1;
      t.errors[r] = row.result().error();
    }
  }
  // The warnings from the margins already in the table (no second copy of the result).
  const auto margin = std::find(spec.outputs.begin(), spec.outputs.end(), CaseOutput::kStabilityMargin);
  std::vector<std::optional<double>> margins(rows);
  for (std::size_t r = 0; r < rows; ++r)
    if (!t.failed(r))
      margins[r] = margin == spec.outputs.end() ? std::nan("")
                                                : t.numbers[spec.variables.size() + (margin - spec.outputs.begin())][r];
  t.warnings = optimiser::studyWarnings(spec, margins);
  return t;
}

TableQuery parseTableQuery(const StudyTable& table, const std::optional<std::string>& sort,
                           const std::optional<std::string>& order, const std::vector<std::string>& filters,
                           const std::optional<std::string>& failed) {
  TableQuery q;
  if (sort && !sort->empty()) q.sort_column = columnOf(table, *sort, "sort");
  if (order && *order != "asc" && !order->empty()) {
    if (*order != "desc") throw badQuery("order", "order is asc or desc, got '" + *order + "'");
    q.descending = true;
  }
  for (const auto& f : filters) q.filters.push_back(filterOf(table, f));
  if (failed && !failed->empty()) {
    if (*failed == "include") q.failed = FailedRows::kInclude;
    else if (*failed == "exclude") q.failed = FailedRows::kExclude;
    else if (*failed == "only") q.failed = FailedRows::kOnly;
    else throw badQuery("failed", "failed is include, exclude or only, got '" + *failed + "'");
  }
  return q;
}

std::vector<std::size_t> matchedRows(const StudyTable& table, const TableQuery& q) {
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < table.rows(); ++r)
    if (matches(table, q, r)) rows.push_back(r);
  if (!q.sort_column) return rows;
  const std::size_t c = *q.sort_column;
  const bool down = q.descending;
  if (c < table.numbers.size()) {
    const std::vector<double>& v = table.numbers[c];
    std::stable_sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      if (std::isnan(v[a])) return false;  // missing values last, in either order
      if (std::isnan(v[b])) return true;
      return down ? v[a] > v[b] : v[a] < v[b];
    });
  } else {
    std::stable_sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      return down ? table.errors[a] > table.errors[b] : table.errors[a] < table.errors[b];
    });
  }
  return rows;
}

std::vector<std::size_t> samplePositions(std::size_t matched, std::size_t count, double* stride) {
  std::vector<std::size_t> out;
  *stride = 1;
  if (matched <= count) {
    for (std::size_t k = 0; k < matched; ++k) out.push_back(k);
    return out;
  }
  if (count <= 1) {
    if (count == 1) out.push_back(0);
    *stride = static_cast<double>(matched);
    return out;
  }
  *stride = static_cast<double>(matched - 1) / static_cast<double>(count - 1);
  for (std::size_t k = 0; k < count; ++k)
    out.push_back(std::min(matched - 1, static_cast<std::size_t>(std::llround(static_cast<double>(k) * *stride))));
  return out;
}

nlohmann::json tableJson(const StudyTable& table, const std::vector<std::size_t>& matched,
                         const std::vector<std::size_t>& positions, std::size_t offset) {
  nlohmann::json columns = nlohmann::json::array();
  for (const auto& c : table.columns) columns.push_back({{"name", c.name}, {"unit", c.unit}, {"role", c.role}});
  nlohmann::json rows = nlohmann::json::array();
  for (const std::size_t p : positions) {
    const std::size_t r = matched.at(p);
    nlohmann::json row = nlohmann::json::array();
    for (const auto& column : table.numbers) {
      const double v = column[r];
      row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
    }
    row.push_back(table.errors[r]);
    rows.push_back(std::move(row));
  }
  return {{"job_id", table.job_id}, {"columns", std::move(columns)}, {"total_rows", table.rows()},
          {"matched_rows", matched.size()}, {"offset", offset}, {"rows", std::move(rows)}, {"warnings", table.warnings}};
}

}  // namespace wheelset::server
