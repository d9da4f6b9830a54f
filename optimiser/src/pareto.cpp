#include "wheelset/optimiser/pareto.hpp"

#include <algorithm>
#include <cmath>

#include "design_grid.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

// Two optima within this fraction of each other are equal: the NLP's relative tolerance (1e-6)
// with a margin for the finite-difference gradients.
constexpr double kEqualRelTol = 1e-5;

constexpr int kAnchorLevels = kParetoAnchorLevels;

bool converged(NlpStatus s) { return s == NlpStatus::kSolved || s == NlpStatus::kAcceptable; }

// B at the versus scenario for the design x.
double versusAt(const ParetoSpec& spec, const std::map<std::string, double>& x, int threads) {
  for (const auto& s : spec.problem.scenarios) {
    if (s.name != spec.versusScenario()) continue;
    AnalysisCase c = s.analysis_case;
    for (const auto& [k, v] : x) c.set(k, v);
    const auto r = evaluateBatch({c}, {spec.versus}, threads);
    if (!r.front().ok) throw NumericalError(info(spec.versus).name, "at the anchor: " + r.front().error);
    return r.front().values.at(info(spec.versus).name);
  }
  throw std::logic_error("pareto: no versus scenario");
}

}  // namespace

ParetoResult paretoFront(const ParetoSpec& spec, const DesignOptions& options, const ParetoProgress& progress) {
  spec.validate();
  const std::string at = spec.versusScenario();
  DesignOptions o = options;
  o.report = false;
  o.time_recheck = false;
  ParetoResult out;
  out.objective = info(spec.problem.objective).name;
  out.versus = info(spec.versus).name;
  out.versus_scenario = at;
  // The problem without its bounds on B at that scenario: the front explores them.
  DesignProblem free = spec.problem;
  std::erase_if(free.constraints, [&](const OutputBound& b) {
    return b.output == spec.versus && (b.scenario == at || b.scenario.empty());
  });
  // B <= eps at its scenario. The stability margin is the largest real part of all eigenvalues,
  // and on the descending branch the rebound and the first torsion mode take turns: their
  // maximum has a kink exactly where the front's optimum sits (both modes on the bound), which
  // Ipopt cannot converge on. Each mode's real part <= eps is the same set, and smooth.
  const bool margin = spec.versus == CaseOutput::kStabilityMargin;
  auto bounded = [&](double eps) {
    DesignProblem p = free;
    for (CaseOutput c : margin ? std::vector<CaseOutput>{CaseOutput::kReboundRealPart, CaseOutput::kTorsionRealPart}
                               : std::vector<CaseOutput>{spec.versus}) {
      OutputBound bound;
      bound.output = c;
      bound.upper = eps;
      bound.scenario = at;
      p.constraints.push_back(bound);
    }
    return p;
  };
  auto solve = [&](const DesignProblem& p) {
    const DesignResult r = optimiseDesign(p, o);
    out.evaluations += r.evaluations;
    return r;
  };
  auto point = [&](const DesignResult& r, double bound) {
    ParetoPoint q;
    q.bound = bound;
    q.status = r.status;
    q.message = r.message;
    q.variables = r.optimum.variables;
    q.objective = r.optimum.objective;
    q.versus = versusAt(spec, q.variables, o.threads);
    ++out.evaluations;
    return q;
  };
  const int total = spec.points;
  auto report = [&](const ParetoPoint& q) {
    if (progress) progress(q, static_cast<int>(out.points.size()), total);
  };
  // Anchor A: A's optimum, B free.
  const DesignResult a = solve(free);
  out.points.push_back(point(a, INFINITY));
  report(out.points.back());
  const double b_a = out.points.back().versus;
  // Anchor B: the lowest B over a grid of designs that satisfy the other constraints (a
  // minimisation of B meets the same kink; a grid point is feasible by evaluation).
  DesignProblem grid = free;
  OutputBound carries_b;  // unbounded: its value is B
  carries_b.output = spec.versus;
  carries_b.scenario = at;
  grid.constraints.push_back(carries_b);
  const detail::BestOnGrid g = detail::bestOnGrid(grid, kAnchorLevels, o.threads);
  out.evaluations += g.evaluations;
  if (!g.found) throw NumericalError("pareto", "no design of a " + std::to_string(kAnchorLevels) +
                                                   "-level grid satisfies the other constraints");
  const double b_min = std::min(g.versus, b_a);
  // From the loose end to the tight one, each solve from its neighbour's design; one that does
  // not converge again from the grid's design, which satisfies every bound down to b_min.
  std::map<std::string, double> start = a.optimum.variables;
  for (int k = 1; k < total; ++k) {
    checkCancelled("the Pareto front");
    const double eps = b_a + (b_min - b_a) * k / (total - 1);
    DesignProblem p = bounded(eps);
    for (auto& v : p.variables) v.start = std::clamp(start.at(v.name), v.lower, v.upper);
    ParetoPoint q = point(solve(p), eps);
    if (!converged(q.status)) {
      for (auto& v : p.variables) v.start = g.variables.at(v.name);
      const ParetoPoint again = point(solve(p), eps);
      if (converged(again.status)) q = again;
    }
    if (converged(q.status)) start = q.variables;
    out.points.push_back(q);
    report(q);
  }
  // A tighter point better than a looser one shows the looser one a local optimum: its design is
  // feasible for the looser bound, so solve that one again from it (tight to loose).
  for (int i = total - 2; i >= 1; --i) {
    const ParetoPoint& tight = out.points[static_cast<std::size_t>(i) + 1];
    ParetoPoint& loose = out.points[static_cast<std::size_t>(i)];
    if (!converged(tight.status) || tight.objective >= loose.objective - kEqualRelTol * std::abs(loose.objective)) continue;
    checkCancelled("the Pareto front");
    DesignProblem p = bounded(loose.bound);
    for (auto& v : p.variables) v.start = tight.variables.at(v.name);
    const ParetoPoint again = point(solve(p), loose.bound);
    if (converged(again.status) && again.objective < loose.objective) loose = again;
  }
  // Dominance and monotonicity over the converged points.
  out.monotone = true;
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    ParetoPoint& p = out.points[i];
    for (const auto& q : out.points)
      if (&q != &p && converged(q.status) && q.objective < p.objective - kEqualRelTol * std::abs(p.objective) &&
          q.versus <= p.versus)
        p.dominated = true;
    if (i > 0 && converged(p.status) && converged(out.points[i - 1].status) &&
        p.objective < out.points[i - 1].objective - kEqualRelTol * std::abs(p.objective))
      out.monotone = false;
  }
  return out;
}

}  // namespace wheelset::optimiser
