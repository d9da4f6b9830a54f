#include "wheelset/optimiser/design_study.hpp"

#include <fstream>

#include "wheelset/optimiser/latin_hypercube.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

std::string_view toString(StudyDesign d) { return d == StudyDesign::kGrid ? "grid" : "lhs"; }

StudyDesign parseStudyDesign(std::string_view text, std::string_view field) {
  if (text == "grid") return StudyDesign::kGrid;
  if (text == "lhs") return StudyDesign::kLatinHypercube;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'", std::string(field) + " is grid or lhs");
}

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
    for (std::size_t i = 0; i < n; ++i) {
      const int levels = s.variables[i].levels;
      x[i] = levels == 1 ? s.variables[i].lower : at(i, static_cast<double>(index[i]) / (levels - 1));
    }
    points.push_back(x);
    std::size_t i = n;
    while (i > 0 && ++index[i - 1] == s.variables[i - 1].levels) index[--i] = 0;
    if (i == 0) break;
  }
  return points;
}

StudyResult runStudy(const StudySpec& s, const BatchProgress& progress) {
  s.validate();
  const auto points = studyPoints(s);
  std::vector<AnalysisCase> cases(points.size(), s.base);
  for (std::size_t k = 0; k < points.size(); ++k)
    for (std::size_t i = 0; i < s.variables.size(); ++i) cases[k].set(s.variables[i].name, points[k][i]);
  std::vector<CaseOutcome> outcomes = evaluateBatch(cases, s.outputs, s.threads, progress);
  StudyResult r;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!outcomes[k].ok) ++r.failed;
    r.rows.push_back(StudyRow{points[k], std::move(outcomes[k])});
  }
  return r;
}

void writeStudyCsv(const std::string& path, const StudySpec& s, const StudyResult& r) {
  std::ofstream f(path);
  if (!f) throw ValidationError("study.csv", "'" + path + "'", "the study CSV is writable");
  f.precision(17);
  f << "# design study: " << toString(s.design) << ", " << r.rows.size() << " cases, " << r.failed << " failed\n";
  f << "# base case: " << s.base.toJson().dump() << '\n';
  for (const auto& v : s.variables) f << v.name << ',';
  for (CaseOutput o : s.outputs) f << info(o).name << ',';
  f << "error\n";
  for (const auto& row : r.rows) {
    for (double x : row.inputs) f << x << ',';
    for (CaseOutput o : s.outputs) {
      if (row.outcome.ok) f << row.outcome.values.at(info(o).name);
      f << ',';
    }
    std::string e = row.outcome.error;
    for (char& ch : e)
      if (ch == ',' || ch == '\n') ch = ';';
    f << e << '\n';
  }
}

}  // namespace wheelset::optimiser
