#include "wheelset/continuation/cycle_continuation.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "arclength.hpp"
#include "shooting.hpp"
#include "spectrum.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/progress.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation {

using detail::ArcPoint;
using detail::ArcProblem;
using detail::ShootingLayout;

namespace {

Vector packCycle(const ShootingLayout& l, const Cycle& c) {
  Vector u(l.size());
  for (int k = 0; k < l.m; ++k) u.segment(k * l.n, l.n) = c.segment_starts[static_cast<std::size_t>(k)];
  u[l.periodIndex()] = c.period_s;
  u[l.parameterIndex()] = c.parameters.primary;
  return u;
}

Vector cycleWeights(const DynamicalSystem& s, const ShootingLayout& l, const Parameters& p, double period,
                    const ContinuationOptions& o) {
  Vector w(l.size());
  const Vector inv_scale = s.stateScale(p).cwiseInverse() / std::sqrt(static_cast<double>(l.m));
  for (int k = 0; k < l.m; ++k) w.segment(k * l.n, l.n) = inv_scale;
  w[l.periodIndex()] = 1.0 / period;  // a relative change of the period counts like a scaled unit
  w[l.parameterIndex()] = o.parameter_weight;
  return w;
}

// The pseudo-arclength problem of a cycle branch with the phase condition taken at `reference`;
// `phis` receives the segments' Phi_k of the last evaluation with a Jacobian.
ArcProblem cycleProblem(const DynamicalSystem& s, const ShootingLayout& l, const Parameters& base, const Vector& reference,
                        const Vector& weights, std::vector<Matrix>& phis) {
  const Vector point = reference.head(l.n);
  const Vector direction = s.rhs(point, detail::cycleParameters(l, reference, base));
  ArcProblem p;
  p.weights = weights;
  p.residual = [&s, l, base, point, direction, &phis](const Vector& u, Matrix* j) {
    return detail::shootingResidual(s, l, u, base, point, direction, j, j ? &phis : nullptr);
  };
  return p;
}

// A cycle this small against the branch's largest (scaled state amplitude) is the equilibrium:
// the branch has come back to a Hopf point (continuing would cross onto its phase-shifted mirror).
constexpr double kShrunkToEquilibrium = 1e-3;

// A turn of the branch with cycles this small against its largest is at a Hopf point, not a fold
// of cycles (the cycles shrink as the square root of the parameter's distance to it).
constexpr double kTurnAtEquilibrium = 1e-2;

// Halvings allowed to separate two crossings: down to this many minimal steps.
constexpr double kSeparatingSteps = 16;

struct BranchRun {
  const DynamicalSystem& s;
  const ContinuationOptions& o;
  const ShootingOptions& so;
  ShootingLayout l;
  Parameters base;
};

// Continues from (u, t) appending to `branch` (whose last cycle is at u).
void runBranch(const BranchRun& run, Vector u, Vector t, CycleBranch& branch, double ds) {
  const auto& [s, o, so, l, base] = run;
  const double range = o.parameter_max - o.parameter_min;
  const double p_start = u[l.parameterIndex()];
  double covered = 0, largest = 0;
  for (const Cycle& c : branch.cycles) largest = std::max(largest, detail::scaledAmplitude(s, c));
  std::vector<Matrix> phis;
  branch.end = BranchEnd::kMaxPoints;
  while (static_cast<int>(branch.cycles.size()) < o.max_points) {
    checkCancelled("cycle continuation");
    const Vector weights = cycleWeights(s, l, branch.cycles.back().parameters, u[l.periodIndex()], o);
    const ArcProblem problem = cycleProblem(s, l, base, u, weights, phis);
    bool last = false;
    const double ds_try = detail::stepToBound(u[l.parameterIndex()], t[l.parameterIndex()], ds, o.parameter_min, o.parameter_max, o.min_step, last);
    std::optional<ArcPoint> next = detail::correctArc(problem, u, t, ds_try, o.newton_tolerance, o.max_newton_iterations);
    if (!next || !(next->u[l.periodIndex()] > 0)) {
      ds *= 0.5;
      if (ds < o.min_step) {
        branch.end = BranchEnd::kStepTooSmall;
        break;
      }
      continue;
    }
    double step = ds_try;
    const double pb = next->u[l.parameterIndex()];
    if (pb < o.parameter_min || pb > o.parameter_max) {
      const double bound = pb < o.parameter_min ? o.parameter_min : o.parameter_max;
      step = ds_try * (bound - u[l.parameterIndex()]) / (pb - u[l.parameterIndex()]);
      next = detail::correctArc(problem, u, t, step, o.newton_tolerance, o.max_newton_iterations);
      if (!next) {
        branch.end = BranchEnd::kParameterBound;
        break;
      }
      last = true;
    }
    Cycle b = detail::makeCycle(s, l, next->u, base, phis);
    const Cycle& a = branch.cycles.back();
    // Two crossings in one step (two pairs through the circle, two multipliers through -1) are
    // located one by one: a shorter step separates them.
    if ((std::abs(detail::countTorus(a) - detail::countTorus(b)) > 2 ||
         std::abs(detail::countPeriodDoubling(a) - detail::countPeriodDoubling(b)) > 1) &&
        ds_try > kSeparatingSteps * o.min_step) {
      ds = 0.5 * ds_try;
      continue;
    }
    const double ta = t[l.parameterIndex()], tb = next->tangent[l.parameterIndex()];
    CycleEvent event = CycleEvent::kNone;
    if ((ta > 0) != (tb > 0) && ta != 0) event = CycleEvent::kFold;
    else if (detail::countPeriodDoubling(a) != detail::countPeriodDoubling(b)) event = CycleEvent::kPeriodDoubling;
    else if (detail::countTorus(a) != detail::countTorus(b)) event = CycleEvent::kNeimarkSacker;
    if (event != CycleEvent::kNone) {
      std::complex<double> target = 0;
      auto psi_of = [&](const Cycle& c, const Vector& tangent) {
        if (event == CycleEvent::kFold) return tangent[l.parameterIndex()];
        if (event == CycleEvent::kPeriodDoubling) return detail::nearest(c.multipliers, -1.0).real() + 1.0;
        return std::abs(detail::nearest(c.multipliers, target)) - 1.0;
      };
      if (event == CycleEvent::kNeimarkSacker) {
        // The pair that crossed: a complex multiplier of b whose nearest at a lies on the other
        // side of the circle; the one nearest the circle if several did.
        double best = INFINITY;
        for (const auto& mu : b.multipliers) {
          if (!detail::isComplex(mu)) continue;
          const bool outside_b = std::abs(mu) > 1.0, outside_a = std::abs(detail::nearest(a.multipliers, mu)) > 1.0;
          if (outside_a != outside_b && std::abs(std::abs(mu) - 1.0) < best) {
            best = std::abs(std::abs(mu) - 1.0);
            target = mu;
          }
        }
      }
      const double psi_b = psi_of(b, next->tangent);
      const std::complex<double> target_b = target;
      if (event == CycleEvent::kNeimarkSacker) target = detail::nearest(a.multipliers, target_b);
      const double psi_a = psi_of(a, t);
      target = target_b;
      std::optional<Cycle> located;
      auto psi_at = [&](double sigma) -> std::optional<double> {
        const std::optional<ArcPoint> pt = detail::correctArc(problem, u, t, sigma, o.newton_tolerance, o.max_newton_iterations);
        if (!pt) return std::nullopt;
        located = detail::makeCycle(s, l, pt->u, base, phis);
        if (event == CycleEvent::kNeimarkSacker) target = detail::nearest(located->multipliers, target);
        return psi_of(*located, pt->tangent);
      };
      if ((psi_a < 0) != (psi_b < 0)) {
        (void)detail::locateOnArc(psi_at, psi_a, step, psi_b, o.locate_tolerance, o.max_locate_iterations);
        // A turn at (nearly) zero amplitude is the branch arriving at a Hopf point, where it
        // would go on onto its own phase-shifted mirror: the branch ends there.
        if (located && event == CycleEvent::kFold &&
            detail::scaledAmplitude(s, *located) < kTurnAtEquilibrium * largest) {
          located->event = CycleEvent::kHopf;
          branch.special.push_back(branch.cycles.size());
          branch.cycles.push_back(std::move(*located));
          branch.end = BranchEnd::kAtEquilibrium;
          break;
        }
        // A fold of cycles has a second multiplier at 1; a turn without one is not a fold.
        if (located && event == CycleEvent::kFold && !detail::hasSecondUnitMultiplier(*located)) located.reset();
        if (located) {
          located->event = event;
          branch.special.push_back(branch.cycles.size());
          branch.cycles.push_back(std::move(*located));
        }
      }
    }
    const double amplitude = detail::scaledAmplitude(s, b);
    largest = std::max(largest, amplitude);
    const bool shrunk = amplitude < kShrunkToEquilibrium * largest;
    branch.cycles.push_back(std::move(b));
    if (shrunk) {
      branch.end = BranchEnd::kAtEquilibrium;
      break;
    }
    covered = std::max(covered, std::abs(next->u[l.parameterIndex()] - p_start));
    u = next->u;
    t = next->tangent;
    ds = detail::nextStep(ds, next->iterations, o.max_step);
    reportProgress(std::min(covered, range), range, [&] {
      const Cycle& c = branch.cycles.back();
      return "cycles: " + s.parameterName(0) + " = " + formatValue(c.parameters.primary) + ", period " +
             formatValue(c.period_s) + " s, " + std::to_string(branch.cycles.size()) + " cycles, " +
             (c.stable() ? "stable" : "unstable");
    });
    if (last) {
      branch.end = BranchEnd::kParameterBound;
      break;
    }
  }
}

}  // namespace

Cycle correctCycle(const DynamicalSystem& s, const Vector& x0, double period_guess_s, const Parameters& p,
                   const ShootingOptions& so, double tolerance, int max_iterations) {
  requirePositive("cycle.period_guess", period_guess_s);
  const ShootingLayout l = detail::layoutOf(s, so, x0, p, period_guess_s);
  const int n = l.n, m = l.m, size = n * m + 1;
  Vector u(l.size());
  Vector x = x0;
  for (int k = 0; k < m; ++k) {
    u.segment(k * n, n) = x;
    x = detail::flow(s, x, p, period_guess_s / m, l.steps_per_segment);
  }
  u[l.periodIndex()] = period_guess_s;
  u[l.parameterIndex()] = p.primary;
  const Vector direction = s.rhs(x0, p);
  const Vector scale = s.stateScale(p);
  std::vector<Matrix> phis;
  Matrix j;
  double reached = INFINITY;
  for (int it = 1; it <= max_iterations; ++it) {
    const Vector r = detail::shootingResidual(s, l, u, p, x0, direction, &j, &phis);
    const Vector du = j.leftCols(size).partialPivLu().solve(-r);
    if (!du.allFinite()) break;
    u.head(size) += du;
    Vector scaled(size);
    for (int k = 0; k < m; ++k) scaled.segment(k * n, n) = du.segment(k * n, n).cwiseQuotient(scale);
    scaled[n * m] = du[n * m] / u[l.periodIndex()];
    reached = scaled.norm();
    if (reached < tolerance) {
      (void)detail::shootingResidual(s, l, u, p, x0, direction, &j, &phis);
      return detail::makeCycle(s, l, u, p, phis);
    }
  }
  throw ConvergenceError("Newton's method on the periodic orbit (multiple shooting) from the given start", tolerance,
                         reached, max_iterations);
}

CycleBranch continueCycles(const DynamicalSystem& s, const Cycle& start, const ContinuationOptions& o,
                           const ShootingOptions& so) {
  o.validate();
  require(!start.segment_starts.empty(), "cycle.start", start.parameters.primary, "the start cycle has its segments");
  require(start.parameters.primary >= o.parameter_min && start.parameters.primary <= o.parameter_max, "continuation.start",
          start.parameters.primary, "continuation.parameter_min <= the start cycle's parameter <= continuation.parameter_max");
  const ShootingLayout l =
      detail::layoutOf(s, so, start.segment_starts.front(), start.parameters, start.period_s, start.steps_per_period);
  require(static_cast<int>(start.segment_starts.size()) == l.m, "cycle.segments", static_cast<double>(start.segment_starts.size()),
          "the start cycle has the shooting options' segments");
  const Vector u = packCycle(l, start);
  std::vector<Matrix> phis;
  const ArcProblem problem = cycleProblem(s, l, start.parameters, u, cycleWeights(s, l, start.parameters, start.period_s, o), phis);
  Matrix j;
  (void)problem.residual(u, &j);
  Vector guess = Vector::Zero(l.size());
  guess[l.parameterIndex()] = o.direction / problem.weights[l.parameterIndex()];
  const Vector t = detail::branchTangent(j, problem.weights, guess);
  CycleBranch branch;
  branch.cycles.push_back(start);
  runBranch(BranchRun{s, o, so, l, start.parameters}, u, t, branch, o.initial_step);
  return branch;
}

CycleBranch continueCyclesFromHopf(const DynamicalSystem& s, const EquilibriumPoint& hopf, const ContinuationOptions& o,
                                   const ShootingOptions& so) {
  o.validate();
  require(hopf.event == EquilibriumEvent::kHopf && hopf.hopf_frequency_rad_s > 0, "cycle.start", hopf.parameters.primary,
          "the start is a located Hopf point");
  const ShootingLayout l =
      detail::layoutOf(s, so, hopf.state, hopf.parameters, 2 * std::numbers::pi / hopf.hopf_frequency_rad_s);
  const int n = l.n, m = l.m;
  const double period = 2 * std::numbers::pi / hopf.hopf_frequency_rad_s;
  // The zero-amplitude cycle at the Hopf point and the direction of the critical ellipse
  // Re(q e^{i theta}) = a cos theta - b sin theta at the segments' phases.
  Vector u(l.size()), t = Vector::Zero(l.size());
  for (int k = 0; k < m; ++k) {
    const double theta = 2 * std::numbers::pi * k / m;
    u.segment(k * n, n) = hopf.state;
    t.segment(k * n, n) = hopf.critical_vector_re * std::cos(theta) - hopf.critical_vector_im * std::sin(theta);
  }
  u[l.periodIndex()] = period;
  u[l.parameterIndex()] = hopf.parameters.primary;
  const Vector weights = cycleWeights(s, l, hopf.parameters, period, o);
  t /= t.cwiseProduct(weights).norm();

  CycleBranch branch;
  Cycle h;
  h.parameters = hopf.parameters;
  h.period_s = period;
  h.segment_starts.assign(m, hopf.state);
  std::vector<std::complex<double>> multipliers;
  for (const auto& lambda : hopf.eigenvalues) multipliers.push_back(std::exp(lambda * period));
  detail::setMultipliers(h, std::move(multipliers));
  h.unstable = hopf.unstable;  // the regime's count: its critical pair is on the circle exactly
  h.steps_per_period = l.steps_per_segment * m;
  h.event = CycleEvent::kHopf;
  h.state_amplitudes = Vector::Zero(n);
  h.output_amplitudes = Vector::Zero(static_cast<int>(s.outputNames().size()));
  h.output_means = s.outputs(hopf.state, hopf.parameters);
  branch.cycles.push_back(h);
  branch.special.push_back(0);

  // First cycle: the arclength constraint along the ellipse fixes its amplitude; the parameter
  // and the period find themselves (sub- or supercritical alike).
  std::vector<Matrix> phis;
  double ds = o.initial_step;
  std::optional<ArcPoint> first;
  while (ds >= o.min_step) {
    const Vector reference = u + ds * t;
    const ArcProblem problem = cycleProblem(s, l, hopf.parameters, reference, weights, phis);
    first = detail::correctArc(problem, u, t, ds, o.newton_tolerance, o.max_newton_iterations);
    if (first) break;
    ds *= 0.5;
  }
  if (!first) {
    branch.end = BranchEnd::kStepTooSmall;
    return branch;
  }
  branch.cycles.push_back(detail::makeCycle(s, l, first->u, hopf.parameters, phis));
  runBranch(BranchRun{s, o, so, l, hopf.parameters}, first->u, first->tangent, branch, ds);
  return branch;
}

}  // namespace wheelset::continuation
