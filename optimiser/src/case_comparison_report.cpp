#include "wheelset/optimiser/case_comparison_report.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <utility>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

constexpr const char* kNotAvailable = "n/a";

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

std::string exact(const std::optional<double>& v) { return v ? formatValue(*v) : kNotAvailable; }

std::string printed(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// A field's value as the text table and the CSV comments show it.
std::string fieldText(const nlohmann::json& v) {
  if (v.is_null()) return "unset";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return formatValue(v.get<double>());
  return v.dump();
}

std::string differenceName(const CaseComparison& c, std::size_t k) { return c.labels[k] + " - " + c.labels[0]; }

}  // namespace

nlohmann::json comparisonJson(const CaseComparison& c) {
  nlohmann::json j;
  j["reference"] = c.labels.at(0);
  j["cases"] = nlohmann::json::array();
  for (std::size_t k = 0; k < c.cases.size(); ++k) j["cases"].push_back({{"label", c.labels[k]}, {"case", c.cases[k].toJson()}});
  j["field_differences"] = nlohmann::json::array();
  for (const FieldDifference& d : c.field_differences) j["field_differences"].push_back({{"field", d.field}, {"values", d.values}});
  j["outputs"] = nlohmann::json::array();
  for (std::size_t o = 0; o < c.outputs.size(); ++o) {
    const CaseOutputInfo& i = info(c.outputs[o]);
    nlohmann::json row = {{"name", i.name}, {"unit", i.unit}, {"meaning", i.meaning}, {"cases", nlohmann::json::array()}};
    for (std::size_t k = 0; k < c.cases.size(); ++k) {
      const ComparisonCell& cell = c.cell(k, o);
      nlohmann::json x = {{"label", c.labels[k]}, {"value", orNull(cell.value)}};
      if (!cell.ok()) x["error"] = cell.error;
      if (k > 0) {
        const ComparisonDifference d = c.difference(k, o);
        x["difference"] = orNull(d.absolute);
        x["difference_percent"] = orNull(d.percent);
      }
      row["cases"].push_back(std::move(x));
    }
    j["outputs"].push_back(std::move(row));
  }
  j["not_evaluated"] = nlohmann::json::array();
  for (std::size_t k = 0; k < c.cases.size(); ++k)
    if (!c.evaluated(k)) j["not_evaluated"].push_back(c.labels[k]);
  return j;
}

ReportTable comparisonTable(const CaseComparison& c) {
  ReportTable t;
  t.name = kCompareAnalysis;
  t.json_pointer = "/csv";
  std::string cases;
  for (const std::string& l : c.labels) cases += (cases.empty() ? "" : ", ") + l;
  t.comments.push_back("cases: " + cases + "; differences to " + c.labels.at(0) + " (in % of |" + c.labels[0] + "|)");
  for (const FieldDifference& d : c.field_differences) {
    std::string line = "differs: " + d.field;
    for (std::size_t k = 0; k < d.values.size(); ++k) line += (k ? ", " : " ") + c.labels[k] + " = " + fieldText(d.values[k]);
    t.comments.push_back(line);
  }
  ReportColumn name{"output", {}, {}}, unit{"unit", {}, {}}, notes{"n/a", {}, {}};
  std::vector<ReportColumn> values, absolute, percent;
  for (std::size_t k = 0; k < c.cases.size(); ++k) {
    values.push_back({c.labels[k], {}, {}});
    if (k > 0) {
      absolute.push_back({differenceName(c, k), {}, {}});
      percent.push_back({differenceName(c, k) + " (%)", {}, {}});
    }
  }
  for (std::size_t o = 0; o < c.outputs.size(); ++o) {
    const CaseOutputInfo& i = info(c.outputs[o]);
    name.text.push_back(i.name);
    unit.text.push_back(i.unit);
    std::string why;
    for (std::size_t k = 0; k < c.cases.size(); ++k) {
      const ComparisonCell& cell = c.cell(k, o);
      values[k].text.push_back(exact(cell.value));
      if (!cell.ok()) why += (why.empty() ? "" : "; ") + c.labels[k] + ": " + cell.error;
      if (k > 0) {
        const ComparisonDifference d = c.difference(k, o);
        absolute[k - 1].text.push_back(exact(d.absolute));
        percent[k - 1].text.push_back(exact(d.percent));
      }
    }
    notes.text.push_back(why);
  }
  t.columns.push_back(std::move(name));
  t.columns.push_back(std::move(unit));
  for (std::size_t k = 0; k < c.cases.size(); ++k) {
    t.columns.push_back(std::move(values[k]));
    if (k > 0) {
      t.columns.push_back(std::move(absolute[k - 1]));
      t.columns.push_back(std::move(percent[k - 1]));
    }
  }
  t.columns.push_back(std::move(notes));
  return t;
}

void writeComparisonText(std::ostream& out, const CaseComparison& c) {
  out << "compare: " << c.cases.size() << " cases, " << c.outputs.size() << " outputs; differences to "
      << c.labels.at(0) << " (in % of |" << c.labels[0] << "|)\n";
  if (c.field_differences.empty()) {
    out << "case fields: the same in every case\n";
  } else {
    out << "case fields that differ:\n";
    std::size_t width = 0;
    for (const FieldDifference& d : c.field_differences) width = std::max(width, d.field.size());
    for (const FieldDifference& d : c.field_differences) {
      out << "  " << d.field << std::string(width - d.field.size(), ' ');
      for (std::size_t k = 0; k < d.values.size(); ++k) out << "   " << c.labels[k] << ": " << fieldText(d.values[k]);
      out << '\n';
    }
  }
  // The table as text cells, then aligned: the first column left, the numbers right.
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header = {"output [unit]"};
  for (std::size_t k = 0; k < c.cases.size(); ++k) {
    header.push_back(c.labels[k]);
    if (k > 0) {
      header.push_back(differenceName(c, k));
      header.push_back("%");
    }
  }
  rows.push_back(header);
  std::vector<std::pair<std::string, std::string>> reasons;  // (label, reason), numbered from 1
  const auto note = [&](const std::string& label, const std::string& why) {
    for (std::size_t i = 0; i < reasons.size(); ++i)
      if (reasons[i].first == label && reasons[i].second == why) return i + 1;
    reasons.emplace_back(label, why);
    return reasons.size();
  };
  for (std::size_t o = 0; o < c.outputs.size(); ++o) {
    const CaseOutputInfo& i = info(c.outputs[o]);
    std::vector<std::string> row = {std::string(i.name) + " [" + i.unit + "]"};
    for (std::size_t k = 0; k < c.cases.size(); ++k) {
      const ComparisonCell& cell = c.cell(k, o);
      row.push_back(cell.ok() ? printed("%.6g", *cell.value)
                              : std::string(kNotAvailable) + " (" + std::to_string(note(c.labels[k], cell.error)) + ")");
      if (k > 0) {
        const ComparisonDifference d = c.difference(k, o);
        // Signed, but zero as 0 (no "+0").
        row.push_back(!d.absolute ? "-" : *d.absolute == 0 ? "0" : printed("%+.6g", *d.absolute));
        row.push_back(!d.percent ? "-" : *d.percent == 0 ? "0 %" : printed("%+.4g %%", *d.percent));
      }
    }
    rows.push_back(std::move(row));
  }
  std::vector<std::size_t> width(header.size(), 0);
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string pad(width[i] - r[i].size(), ' ');
      out << (i == 0 ? r[i] + pad : "  " + pad + r[i]);
    }
    out << '\n';
  }
  if (!reasons.empty()) {
    out << "n/a:\n";
    for (std::size_t i = 0; i < reasons.size(); ++i)
      out << "  (" << i + 1 << ") " << reasons[i].first << ": " << reasons[i].second << '\n';
  }
  for (std::size_t k = 0; k < c.cases.size(); ++k)
    if (!c.evaluated(k)) out << "case " << c.labels[k] << ": no output could be evaluated\n";
}

AnalysisReport comparisonReport(const CaseComparison& c) {
  AnalysisReport r;
  r.analysis = kCompareAnalysis;
  r.summary = comparisonJson(c);
  r.tables.push_back(comparisonTable(c));
  return r;
}

}  // namespace wheelset::optimiser
