#include "design_sensitivity.hpp"

#include "wheelset/optimiser/case_comparison.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace wheelset::optimiser::detail {

namespace {

constexpr int kScanPoints = kReportScanPoints;
constexpr int kBisections = kReportBisections;
// Finite-difference step as a fraction of the range: the NLP's own (nlp.hpp), whose noise
// (~1e-7 relative) it was chosen for.
constexpr double kGradientStep = 1e-5;

// Violation of every constraint at a point: > tolerance is infeasible; the largest names the
// constraint that ends an interval.
struct Feasibility {
  bool feasible = false;
  std::string limit;  // the most violated constraint (or the model's failure)
};

Feasibility feasibility(const DesignModel& m, const PointValues& v, double tolerance) {
  if (!v.ok) return {false, "the model fails (" + v.error + ")"};
  Feasibility f{true, ""};
  double worst = tolerance;
  for (std::size_t i = 0; i < v.constraints.size(); ++i) {
    const OutputBound& b = m.problem().constraints[m.constraints()[i].bound];
    // Relative to the bound, as the NLP sees it (design_model.hpp).
    const double value = v.constraints[i] * m.constraintScale(i);
    const double violation = std::max(b.lower - value, value - b.upper) / m.constraintScale(i);
    if (violation > worst) {
      worst = violation;
      f = {false, m.problem().constraintName(m.constraints()[i])};
    }
  }
  return f;
}

double slackOf(const OutputBound& b, double value) { return std::min(value - b.lower, b.upper - value); }

double boundScale(double b) { return b != 0 ? std::abs(b) : 1.0; }

}  // namespace

void analyseOptimum(DesignModel& m, const std::vector<double>& x, const std::vector<double>& x_ref,
                    const NlpOptions& options, DesignResult& out) {
  const DesignProblem& p = m.problem();
  const std::size_t n = x.size(), nc = m.constraints().size();
  // The centre, the reference, and the 2n difference points, one batch.
  std::vector<std::vector<double>> pts = {x, x_ref};
  std::vector<double> h(n);
  std::vector<int> side(n, 0);  // 0 central, +1 forward (at the lower bound), -1 backward
  for (std::size_t j = 0; j < n; ++j) {
    const DesignVariable& v = p.variables[j];
    h[j] = kGradientStep * (v.upper - v.lower);
    side[j] = x[j] - h[j] < v.lower ? 1 : x[j] + h[j] > v.upper ? -1 : 0;
    for (const int k : {1, 2}) {
      std::vector<double> q = x;
      q[j] += side[j] == 0 ? (k == 1 ? h[j] : -h[j]) : side[j] * k * h[j];
      pts.push_back(q);
    }
  }
  const std::vector<PointValues> r = m.evaluate(pts);
  const PointValues& c0 = r[0];
  if (!c0.ok || !r[1].ok) return;
  // Derivative of a value g(point) in variable j.
  auto derivative = [&](std::size_t j, auto g) {
    const double f0 = g(r[0]), f1 = g(r[2 + 2 * j]), f2 = g(r[3 + 2 * j]);
    if (side[j] == 0) return (f1 - f2) / (2 * h[j]);
    return side[j] * (-3 * f0 + 4 * f1 - f2) / (2 * h[j]);
  };
  bool gradients_ok = true;
  for (std::size_t k = 2; k < r.size(); ++k) gradients_ok = gradients_ok && r[k].ok;
  Eigen::VectorXd grad_f = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  Eigen::MatrixXd grad_c = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nc), static_cast<Eigen::Index>(n));
  if (gradients_ok)
    for (std::size_t j = 0; j < n; ++j) {
      grad_f(static_cast<Eigen::Index>(j)) = derivative(j, [&](const PointValues& v) { return m.aggregate(v.objectives); });
      for (std::size_t i = 0; i < nc; ++i)
        grad_c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            derivative(j, [&](const PointValues& v) { return v.constraints[i] * m.constraintScale(i); });
    }

  // Constraints: value, slack, active side.
  out.constraints.clear();
  std::vector<Eigen::VectorXd> active_columns;
  std::vector<std::pair<bool, std::size_t>> active_owner;  // (is a constraint, index)
  for (std::size_t i = 0; i < nc; ++i) {
    const auto& at = m.constraints()[i];
    const OutputBound& b = p.constraints[at.bound];
    ConstraintReport c;
    c.name = p.constraintName(at);
    c.output = info(b.output).name;
    c.scenario = p.scenarios[at.scenario].name;
    c.lower = b.lower;
    c.upper = b.upper;
    c.value = c0.constraints[i] * m.constraintScale(i);
    c.reference_value = r[1].constraints[i] * m.constraintScale(i);
    c.slack = slackOf(b, c.value);
    c.reference_slack = slackOf(b, c.reference_value);
    if (std::isfinite(b.upper) && std::abs(c.value - b.upper) <= kActiveRelativeTolerance * boundScale(b.upper))
      c.active_bound = "upper";
    else if (std::isfinite(b.lower) && std::abs(c.value - b.lower) <= kActiveRelativeTolerance * boundScale(b.lower))
      c.active_bound = "lower";
    c.active = !c.active_bound.empty();
    if (c.active) {
      active_columns.push_back(grad_c.row(static_cast<Eigen::Index>(i)).transpose());
      active_owner.push_back({true, i});
    }
    out.constraints.push_back(c);
  }
  out.variable_reports.clear();
  for (std::size_t j = 0; j < n; ++j) {
    const DesignVariable& v = p.variables[j];
    VariableReport vr;
    vr.name = v.name;
    vr.value = x[j];
    vr.lower = v.lower;
    vr.upper = v.upper;
    vr.gradient = grad_f(static_cast<Eigen::Index>(j));
    const double tol = kActiveRelativeTolerance * (v.upper - v.lower);
    vr.active_bound = x[j] <= v.lower + tol ? "lower" : x[j] >= v.upper - tol ? "upper" : "";
    if (!vr.active_bound.empty()) {
      active_columns.push_back(Eigen::VectorXd::Unit(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(j)));
      active_owner.push_back({false, j});
    }
    out.variable_reports.push_back(vr);
  }
  // grad f = sum sigma_i grad(active_i): sigma_i = d(optimal objective) / d(bound_i); what the
  // active set leaves unexplained, scaled by each variable's range, relative to the optimum.
  if (gradients_ok) {
    Eigen::VectorXd residual = grad_f;
    if (!active_columns.empty()) {
      Eigen::MatrixXd a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(active_columns.size()));
      for (std::size_t k = 0; k < active_columns.size(); ++k) a.col(static_cast<Eigen::Index>(k)) = active_columns[k];
      const Eigen::VectorXd sigma = a.colPivHouseholderQr().solve(grad_f);
      residual -= a * sigma;
      for (std::size_t k = 0; k < active_owner.size(); ++k) {
        const double s = sigma(static_cast<Eigen::Index>(k));
        if (active_owner[k].first) out.constraints[active_owner[k].second].sensitivity = s;
        else out.variable_reports[active_owner[k].second].bound_sensitivity = s;
      }
    }
    double worst = 0;
    for (std::size_t j = 0; j < n; ++j)
      worst = std::max(worst, std::abs(residual(static_cast<Eigen::Index>(j))) * (p.variables[j].upper - p.variables[j].lower));
    const double f_opt = std::abs(m.aggregate(c0.objectives));
    out.kkt_residual = f_opt > 0 ? worst / f_opt : worst;
  }

  // Feasible interval of each variable, the others held: scan, then bisect both ends.
  std::vector<std::vector<double>> scan;
  for (std::size_t j = 0; j < n; ++j)
    for (int k = 0; k < kScanPoints; ++k) {
      std::vector<double> q = x;
      const DesignVariable& v = p.variables[j];
      q[j] = v.lower + (v.upper - v.lower) * k / (kScanPoints - 1);
      scan.push_back(q);
    }
  const std::vector<PointValues> sv = m.evaluate(scan);
  const double f_opt = m.aggregate(c0.objectives);
  struct End {
    double inside, outside;  // a feasible and an infeasible value of the variable
    bool open = false;       // the interval reaches the bound
    std::string limit;
  };
  std::vector<End> ends(2 * n);
  std::vector<double> fmin(n, f_opt), fmax(n, f_opt), range_min(n, f_opt), range_max(n, f_opt);
  for (std::size_t q = 0; q < sv.size(); ++q)
    if (sv[q].ok) {
      const double fq = m.aggregate(sv[q].objectives);
      range_min[q / kScanPoints] = std::min(range_min[q / kScanPoints], fq);
      range_max[q / kScanPoints] = std::max(range_max[q / kScanPoints], fq);
    }
  for (std::size_t j = 0; j < n; ++j) {
    const DesignVariable& v = p.variables[j];
    auto at = [&](int k) { return v.lower + (v.upper - v.lower) * k / (kScanPoints - 1); };
    const double t = (x[j] - v.lower) / (v.upper - v.lower) * (kScanPoints - 1);
    for (int dir : {-1, 1}) {
      End& e = ends[2 * j + (dir > 0 ? 1 : 0)];
      e.inside = x[j];
      int k = dir < 0 ? static_cast<int>(std::ceil(t - 1e-9)) : static_cast<int>(std::floor(t + 1e-9));
      if (dir < 0 && at(k) >= x[j]) --k;
      if (dir > 0 && at(k) <= x[j]) ++k;
      e.open = true;
      for (; k >= 0 && k < kScanPoints; k += dir) {
        const PointValues& pv = sv[j * kScanPoints + static_cast<std::size_t>(k)];
        const Feasibility f = feasibility(m, pv, options.constraint_tolerance);
        if (!f.feasible) {
          e.open = false;
          e.outside = at(k);
          e.limit = f.limit;
          break;
        }
        e.inside = at(k);
        const double fk = m.aggregate(pv.objectives);
        fmin[j] = std::min(fmin[j], fk);
        fmax[j] = std::max(fmax[j], fk);
      }
      if (e.open) e.inside = dir < 0 ? v.lower : v.upper;
    }
  }
  for (int step = 0; step < kBisections; ++step) {
    std::vector<std::vector<double>> mid;
    std::vector<std::size_t> which;
    for (std::size_t e = 0; e < ends.size(); ++e) {
      if (ends[e].open) continue;
      std::vector<double> q = x;
      q[e / 2] = 0.5 * (ends[e].inside + ends[e].outside);
      mid.push_back(q);
      which.push_back(e);
    }
    if (mid.empty()) break;
    const std::vector<PointValues> mv = m.evaluate(mid);
    for (std::size_t k = 0; k < mid.size(); ++k) {
      End& e = ends[which[k]];
      const std::size_t j = which[k] / 2;
      const Feasibility f = feasibility(m, mv[k], options.constraint_tolerance);
      if (f.feasible) {
        e.inside = mid[k][j];
        const double fk = m.aggregate(mv[k].objectives);
        fmin[j] = std::min(fmin[j], fk);
        fmax[j] = std::max(fmax[j], fk);
      } else {
        e.outside = mid[k][j];
        e.limit = f.limit;
      }
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    VariableReport& vr = out.variable_reports[j];
    vr.feasible_lower = ends[2 * j].inside;
    vr.feasible_upper = ends[2 * j + 1].inside;
    vr.limited_below_by = ends[2 * j].open ? "bound" : ends[2 * j].limit;
    vr.limited_above_by = ends[2 * j + 1].open ? "bound" : ends[2 * j + 1].limit;
    vr.feasible_variation = fmax[j] - fmin[j];
    vr.objective_variation = range_max[j] - range_min[j];
    vr.flat = vr.objective_variation < kFlatRelativeVariation * std::abs(f_opt);
  }
}

std::vector<ScenarioOutputs> compareOutputs(DesignModel& m, const std::vector<double>& x,
                                            const std::vector<double>& x_ref, bool time_domain) {
  const DesignProblem& p = m.problem();
  // The coexistence margins (a continuation per case, seconds with a subcritical Hopf point) only
  // when the problem names one: its objective or a constraint.
  bool bifurcation = info(p.objective).cost == OutputCost::kBifurcation;
  for (const auto& b : p.constraints) bifurcation = bifurcation || info(b.output).cost == OutputCost::kBifurcation;
  std::vector<AnalysisCase> cases;
  std::vector<std::vector<CaseOutput>> outputs;
  for (const auto* point : {&x, &x_ref})
    for (std::size_t s = 0; s < p.scenarios.size(); ++s) {
      std::vector<CaseOutput> list;
      for (const auto& i : caseOutputs())
        if ((!isTimeDomain(i.output) || (time_domain && p.scenarios[s].in_objective)) &&
            (i.cost != OutputCost::kBifurcation || bifurcation))
          list.push_back(i.output);
      cases.push_back(m.caseAt(s, *point));
      outputs.push_back(list);
    }
  std::vector<CaseOutcome> r = evaluateBatchEach(cases, outputs, m.threads());
  m.count(cases.size());
  // A case that fails with every output: one output at a time, to say which cannot be had.
  std::vector<AnalysisCase> retry;
  std::vector<std::vector<CaseOutput>> retry_outputs;
  std::vector<std::size_t> retry_of;
  for (std::size_t k = 0; k < r.size(); ++k)
    if (!r[k].ok)
      for (CaseOutput o : outputs[k]) {
        retry.push_back(cases[k]);
        retry_outputs.push_back({o});
        retry_of.push_back(k);
      }
  const std::vector<CaseOutcome> single = evaluateBatchEach(retry, retry_outputs, m.threads());
  m.count(retry.size());
  std::vector<std::map<std::string, std::string>> errors(r.size());
  for (std::size_t q = 0; q < single.size(); ++q) {
    const std::string name = info(retry_outputs[q].front()).name;
    if (single[q].ok) r[retry_of[q]].values[name] = single[q].values.at(name);
    else errors[retry_of[q]][name] = single[q].error;
  }
  std::vector<ScenarioOutputs> out;
  const std::size_t ns = p.scenarios.size();
  for (std::size_t s = 0; s < ns; ++s) {
    ScenarioOutputs so;
    so.scenario = p.scenarios[s].name;
    so.optimum = r[s].values;
    so.reference = r[ns + s].values;
    so.optimum_errors = errors[s];
    so.reference_errors = errors[ns + s];
    out.push_back(so);
  }
  return out;
}

}  // namespace wheelset::optimiser::detail
