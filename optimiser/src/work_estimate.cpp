#include "wheelset/optimiser/work_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::optimiser {

namespace {

// Ipopt's line search tries about this many points per iteration beyond the gradient's (its
// backtracking rarely halves more than twice on these smooth objectives).
constexpr double kLineSearchPointsPerIteration = 3;
// A Levenberg-Marquardt iteration evaluates the centre and a central-difference Jacobian; a
// rejected step adds one more centre.
constexpr double kFitPointsPerParameter = 2;
// A study row's result besides its case JSON: inputs, outputs, flags.
constexpr double kRowBytesPerNumber = 24.0;
// The cases a study's estimate looks at for its costliest one: every corner of the variables'
// box up to this many variables (the cost is monotone in each variable it depends on), else
// each variable's bounds one at a time.
constexpr std::size_t kMaxCornerVariables = 6;

// The costliest case a box of variable values may give: the cost grows monotonically with each
// variable it depends on (duration, line count, 1/step), so the box's corners bound it.
WorkEstimate costliestCase(const AnalysisCase& base, const std::vector<std::pair<std::string, std::pair<double, double>>>& box,
                           const std::vector<CaseOutput>& outputs, const std::string& case_field) {
  WorkEstimate worst = estimateEvaluation(base, outputs, case_field);
  auto consider = [&](const AnalysisCase& c) {
    const WorkEstimate e = estimateEvaluation(c, outputs, case_field);
    if (e.cpu_seconds > worst.cpu_seconds) worst.cpu_seconds = e.cpu_seconds, worst.driver = e.driver;
    worst.peak_bytes = std::max(worst.peak_bytes, e.peak_bytes);
    worst.result_bytes = std::max(worst.result_bytes, e.result_bytes);
  };
  if (box.size() <= kMaxCornerVariables) {
    for (std::size_t mask = 0; mask < (std::size_t{1} << box.size()); ++mask) {
      AnalysisCase c = base;
      for (std::size_t i = 0; i < box.size(); ++i)
        c.set(box[i].first, (mask >> i & 1) ? box[i].second.second : box[i].second.first);
      consider(c);
    }
  } else {
    for (const auto& [name, range] : box)
      for (double v : {range.first, range.second}) {
        AnalysisCase c = base;
        c.set(name, v);
        consider(c);
      }
  }
  return worst;
}

}  // namespace

WorkEstimate estimateStudy(const StudySpec& s, const std::string& case_field) {
  std::vector<std::pair<std::string, std::pair<double, double>>> box;
  double cases = 1;
  for (const auto& v : s.variables) {
    box.push_back({v.name, {v.lower, v.upper}});
    cases *= s.design == StudyDesign::kGrid ? std::max(1, v.levels) : 1.0;
  }
  if (s.design == StudyDesign::kLatinHypercube) cases = s.samples;
  WorkEstimate one = costliestCase(s.base, box, s.outputs, case_field);
  one.result_bytes += kRowBytesPerNumber * static_cast<double>(s.variables.size() + s.outputs.size());
  WorkEstimate e = repeated(one, cases, resolveThreads(s.threads));
  if (e.driver.empty() || one.cpu_seconds * cases < 1.0) e.driver = "the number of cases (levels or samples)";
  return e;
}

WorkEstimate estimateDesign(const DesignProblem& p, const DesignOptions& o) {
  std::vector<std::pair<std::string, std::pair<double, double>>> box;
  for (const auto& v : p.variables) box.push_back({v.name, {v.lower, v.upper}});
  std::vector<CaseOutput> outputs{p.objective};
  for (const auto& b : p.constraints) outputs.push_back(b.output);
  WorkEstimate point;
  for (const auto& s : p.scenarios) point = then(point, costliestCase(s.analysis_case, box, outputs, "scenario case"));
  const double n = static_cast<double>(p.variables.size());
  const double per_iteration = 2 * n + 1 + kLineSearchPointsPerIteration;
  // The solve, then the report at the optimum: its gradient, each variable's scan and bisections.
  const double report = o.report ? 2 + (2 * n + 1) + n * (kReportScanPoints + 2.0 * kReportBisections) : 0.0;
  const double points =
      static_cast<double>(std::max(1, o.nlp.starts)) * (o.nlp.max_iterations + 1.0) * per_iteration + report;
  WorkEstimate e = repeated(point, points, resolveThreads(o.threads));
  e.result_bytes = 1e3 * points;  // the progress history
  // The start points (a Latin hypercube of `starts` x n) are held at once.
  e.peak_bytes += 8.0 * n * static_cast<double>(std::max(1, o.nlp.starts));
  e.driver = o.nlp.starts > 1 ? "starts" : "max_iterations";
  if (o.time_recheck) {
    std::vector<CaseOutput> time{timeDomainCounterpart(p.objective)};
    for (const auto& s : p.scenarios) {
      const WorkEstimate t = repeated(estimateEvaluation(s.analysis_case, time, "scenario case"), 2);
      const std::string driver = e.driver;
      e = then(e, t);
      if (t.cpu_seconds < e.cpu_seconds / 2) e.driver = driver;
    }
  }
  return e;
}

WorkEstimate estimatePareto(const ParetoSpec& spec, const DesignOptions& o) {
  DesignOptions one = o;
  one.report = false;
  one.time_recheck = false;
  // A solve per point and at most one re-solve each, the loose anchor, and the grid of the tight
  // anchor counted in solves (a solve's budget is its points, estimateDesign).
  const double n = static_cast<double>(spec.problem.variables.size());
  const double solve_points = (one.nlp.max_iterations + 1.0) * (2 * n + 1 + kLineSearchPointsPerIteration);
  const double grid_solves = std::pow(kParetoAnchorLevels, n) / solve_points;
  WorkEstimate e = repeated(estimateDesign(spec.problem, one), 2.0 * spec.points + 1.0 + grid_solves);
  e.driver = "points";
  return e;
}

WorkEstimate estimateHopf(const AnalysisCase&, const AnalysisOptions& o, int threads) {
  const std::string degrees = o.text("degrees", kDefaultHopfDegrees);
  const double points = 1.0 + static_cast<double>(std::count(degrees.begin(), degrees.end(), ','));
  AnalysisOptions free_motion({{"duration", o.text("duration", "20")}}, o.field(""));
  WorkEstimate one = estimateAnalysis(AnalysisKind::kFreeMotion, AnalysisCase{}, free_motion);
  one.result_bytes = 1e3;  // a row per point: the trajectories are not kept
  WorkEstimate e = repeated(one, points, resolveThreads(threads));
  if (points > 1 && one.cpu_seconds < 1) e.driver = o.field("degrees");
  return e;
}

WorkEstimate estimateFit(const AnalysisCase& c, int free_parameters, int max_iterations, const std::string& field) {
  const WorkEstimate one = estimateEvaluation(c, {CaseOutput::kTractionForceRms}, "case");
  const double points = (max_iterations + 1.0) * (kFitPointsPerParameter * free_parameters + 1);
  WorkEstimate e = repeated(one, points, 1);
  e.driver = field;
  e.result_bytes = 1e5;  // the fitted file, residual table and history
  return e;
}

}  // namespace wheelset::optimiser
