#include "wheelset/optimiser/design_study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "wheelset/numerics/csv_text.hpp"
#include "wheelset/optimiser/latin_hypercube.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

std::string_view toString(StudyDesign d) { return d == StudyDesign::kGrid ? "grid" : "lhs"; }

StudyDesign parseStudyDesign(std::string_view text, std::string_view field) {
  if (text == "grid") return StudyDesign::kGrid;
  if (text == "lhs") return StudyDesign::kLatinHypercube;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'", std::string(field) + " is grid or lhs");
}

namespace {

double levelValue(const StudyVariable& v, int level) {
  // As the grid has always placed its points (bit for bit): lower + u (upper - lower).
  return v.levels == 1 ? v.lower : v.lower + static_cast<double>(level) / (v.levels - 1) * (v.upper - v.lower);
}

// A Latin-hypercube coordinate strictly inside the range and not at a round fraction of it: a
// field that takes only some values (the seed: integers) is refused by it.
constexpr double kInteriorProbeFraction = 0.3183098861837907;  // 1/pi

// Every value the study gives the variable is one its field takes and leaves the case valid,
// so that a study is refused before it runs rather than failing in every row. A parameter key
// takes any number here (its value is checked with the case's models, per row); case fields
// are checked level by level (grid) or at the ends and inside the range (Latin hypercube).
void requireExpandable(const AnalysisCase& base, const StudyVariable& v, const std::string& f, StudyDesign design) {
  if (v.name != "seed" && std::find(AnalysisCase::numericFields().begin(), AnalysisCase::numericFields().end(), v.name) ==
                              AnalysisCase::numericFields().end())
    return;
  auto check = [&](double x, const std::string& field, const std::string& value, const std::string& which) {
    AnalysisCase probe = base;
    try {
      probe.set(v.name, x);
      probe.validate();
    } catch (const ValidationError& e) {
      throw ValidationError(field, value, which + ": " + e.rule());
    }
  };
  if (design == StudyDesign::kGrid) {
    for (int l = 0; l < v.levels; ++l) {
      const double x = levelValue(v, l);
      check(x, f + ".levels", formatValue(x),
            "every level is a value " + v.name + " takes (level " + std::to_string(l + 1) + " of " +
                std::to_string(v.levels) + ")");
    }
    return;
  }
  check(v.lower, f + ".lower", formatValue(v.lower), "the lower end is a value " + v.name + " takes");
  check(v.upper, f + ".upper", formatValue(v.upper), "the upper end is a value " + v.name + " takes");
  if (v.upper > v.lower) {
    const double x = v.lower + kInteriorProbeFraction * (v.upper - v.lower);
    check(x, f + ".name", "'" + v.name + "'",
          "a Latin hypercube samples anywhere in the range (e.g. " + formatValue(x) + "), each a value " + v.name +
              " takes (use a grid of such values)");
  }
}

}  // namespace

void StudySpec::validate() const {
  base.validate();
  require(!variables.empty(), "study.variables", 0.0, "at least one study variable");
  require(!outputs.empty(), "study.outputs", 0.0, "at least one output");
  constexpr double kMaxCases = 1e6;  // a study this large belongs on MPI ranks, not one process
  double cases = design == StudyDesign::kGrid ? 1.0 : samples;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const StudyVariable& v = variables[i];
    const std::string f = indexedField("study.variables", i);
    requireFinite(f + ".lower", v.lower);
    requireFinite(f + ".upper", v.upper);
    require(v.lower <= v.upper, f + ".lower", v.lower, f + ".lower <= " + f + ".upper (= " + formatValue(v.upper) + ")");
    require(v.levels >= 1, f + ".levels", v.levels, f + ".levels >= 1");
    AnalysisCase probe = base;
    probe.set(v.name, v.lower);  // the name must be a case field or a parameter key
    requireExpandable(base, v, f, design);
    if (design == StudyDesign::kGrid) cases *= v.levels;
  }
  if (design == StudyDesign::kLatinHypercube) require(samples >= 1, "study.samples", samples, "study.samples >= 1");
  require(cases <= kMaxCases, "study.cases", cases, "at most 1e6 cases in one study");
  require(threads >= 0, "study.threads", threads, "study.threads >= 0 (0: all cores)");
}

std::vector<std::vector<double>> studyPoints(const StudySpec& s) {
  std::vector<std::vector<double>> points;
  const std::size_t n = s.variables.size();
  auto at = [&](std::size_t i, double u) { return s.variables[i].lower + u * (s.variables[i].upper - s.variables[i].lower); };
  if (s.design == StudyDesign::kLatinHypercube) {
    for (const auto& u : latinHypercube(static_cast<std::size_t>(s.samples), n, s.seed)) {
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = at(i, u[i]);
      points.push_back(x);
    }
    return points;
  }
  std::vector<int> index(n, 0);
  while (true) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = levelValue(s.variables[i], index[i]);
    points.push_back(x);
    std::size_t i = n;
    while (i > 0 && ++index[i - 1] == s.variables[i - 1].levels) index[--i] = 0;
    if (i == 0) break;
  }
  return points;
}

std::size_t studyRowCount(const StudySpec& s) {
  if (s.design == StudyDesign::kLatinHypercube) return static_cast<std::size_t>(std::max(0, s.samples));
  std::size_t n = 1;
  for (const StudyVariable& v : s.variables) n *= static_cast<std::size_t>(std::max(0, v.levels));
  return n;
}

StudyExpansion expandStudy(const StudySpec& s, const std::vector<std::vector<double>>& points, std::size_t begin,
                           std::size_t end) {
  end = std::min(end, points.size());
  StudyExpansion x;
  x.first = std::min(begin, end);
  x.errors.resize(end - x.first);
  for (std::size_t k = x.first; k < end; ++k) {
    AnalysisCase c = s.base;
    try {
      // ValidationError: an input its field does not take (StudySpec::validate refuses such a
      // study up front); that row's error, and the study goes on.
      for (std::size_t i = 0; i < s.variables.size(); ++i) c.set(s.variables[i].name, points[k].at(i));
    } catch (const ValidationError& e) {
      x.errors[k - x.first] = e.what();
      continue;
    }
    x.cases.push_back(std::move(c));
    x.rows.push_back(k);
  }
  return x;
}

StudyResult runStudy(const StudySpec& s, const BatchProgress& progress) {
  s.validate();
  const auto points = studyPoints(s);
  const StudyExpansion x = expandStudy(s, points);
  return studyResult(points, x.inRowOrder(evaluateBatch(x.cases, s.outputs, s.threads, progress)));
}

StudyResult studyResult(const std::vector<std::vector<double>>& points, std::vector<CaseOutcome> outcomes) {
  StudyResult r;
  for (std::size_t k = 0; k < points.size() && k < outcomes.size(); ++k) {
    if (!outcomes[k].ok) ++r.failed;
    r.rows.push_back(StudyRow{points[k], std::move(outcomes[k])});
  }
  return r;
}

// The unstable rows listed in a warning at most; the count names them all.
constexpr std::size_t kListedUnstableRows = 20;

std::vector<std::string> studyWarnings(const StudySpec& s, const StudyResult& r) {
  const std::string margin = info(CaseOutput::kStabilityMargin).name;
  std::vector<std::optional<double>> margins(r.rows.size());
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const CaseOutcome& o = r.rows[k].outcome;
    if (!o.ok) continue;
    const auto it = o.values.find(margin);
    margins[k] = it != o.values.end() ? it->second : std::nan("");  // NaN: evaluated, no margin
  }
  return studyWarnings(s, margins);
}

std::vector<std::string> studyWarnings(const StudySpec& s, const std::vector<std::optional<double>>& margins) {
  std::string linear;
  for (CaseOutput o : s.outputs)
    if (info(o).cost == OutputCost::kLinearForcedResponse) {
      if (!linear.empty()) linear += ", ";
      linear += info(o).name;
    }
  if (linear.empty()) return {};
  const std::string margin = info(CaseOutput::kStabilityMargin).name;
  if (std::find(s.outputs.begin(), s.outputs.end(), CaseOutput::kStabilityMargin) == s.outputs.end())
    return {"the linearised outputs (" + linear + ") describe a steady state only where the stationary regime is "
            "stable (" + margin + " <= 0), which this study cannot tell: request " + margin + " alongside them"};
  std::size_t evaluated = 0;
  std::vector<std::size_t> unstable;
  for (std::size_t k = 0; k < margins.size(); ++k) {
    if (!margins[k]) continue;  // a failed row
    ++evaluated;
    if (!std::isnan(*margins[k]) && !linearOutputsDescribeSteadyState(*margins[k])) unstable.push_back(k + 1);
  }
  if (unstable.empty()) return {};
  std::string rows;
  for (std::size_t i = 0; i < unstable.size() && i < kListedUnstableRows; ++i) {
    if (!rows.empty()) rows += ", ";
    rows += std::to_string(unstable[i]);
  }
  if (unstable.size() > kListedUnstableRows) {
    rows += " and ";
    rows += std::to_string(unstable.size() - kListedUnstableRows);
    rows += " more";
  }
  std::string w = std::to_string(unstable.size());
  w += " of ";
  w += std::to_string(evaluated);
  w += " evaluated rows have an unstable stationary regime (";
  w += margin;
  w += " > 0): their linearised outputs (";
  w += linear;
  w += ") describe no steady state (a disturbance grows); linearised outputs need ";
  w += margin;
  w += " <= 0. Use the time-domain outputs (*_rms_time_*) or the free-motion and bifurcation analyses there "
       "(rows ";
  w += rows;
  w += ", numbered from 1 in row order)";
  return {w};
}

void writeStudyCsv(const std::string& path, const StudySpec& s, const StudyResult& r) {
  std::ofstream f(path);
  if (!f) throw ValidationError("study.csv", "'" + path + "'", "the study CSV is writable");
  writeStudyCsv(f, s, r);
}

void writeStudyCsv(std::ostream& f, const StudySpec& s, const StudyResult& r) {
  f << "# design study: " << toString(s.design) << ", " << r.rows.size() << " cases, " << r.failed << " failed\n";
  f << "# base case: " << s.base.toJson().dump() << '\n';
  for (std::string w : studyWarnings(s, r)) {
    for (char& ch : w)
      if (ch == '\n' || ch == '\r') ch = ' ';  // one comment line each
    f << "# warning: " << w << '\n';
  }
  for (const auto& v : s.variables) f << v.name << ',';
  for (CaseOutput o : s.outputs) f << info(o).name << ',';
  f << "error\n";
  for (const auto& row : r.rows) {
    for (double x : row.inputs) {
      writeCsvNumber(f, x);  // shortest round-trip form: 0.1325, not 0.13250000000000001
      f << ',';
    }
    for (CaseOutput o : s.outputs) {
      if (row.outcome.ok) writeCsvNumber(f, row.outcome.values.at(info(o).name));
      f << ',';
    }
    std::string e = row.outcome.error;
    for (char& ch : e)
      if (ch == ',' || ch == '\n') ch = ';';
    f << e << '\n';
  }
}

}  // namespace wheelset::optimiser
