#include "wheelset/continuation/equilibrium_continuation.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "arclength.hpp"
#include "spectrum.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/progress.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation {

const char* toString(EquilibriumEvent e) {
  switch (e) {
    case EquilibriumEvent::kNone: return "";
    case EquilibriumEvent::kHopf: return "Hopf";
    case EquilibriumEvent::kFold: return "fold";
  }
  return "?";
}

Vector solveEquilibrium(const DynamicalSystem& s, const Vector& x0, const Parameters& p, double tolerance,
                        int max_iterations) {
  Vector x = x0;
  Matrix j;
  double step = 0;
  for (int it = 1; it <= max_iterations; ++it) {
    const Vector f = s.rhs(x, p, &j);
    const Vector dx = j.partialPivLu().solve(-f);
    if (!dx.allFinite()) break;
    x += dx;
    step = dx.norm() / (1.0 + x.norm());
    if (step < tolerance) return x;
  }
  throw ConvergenceError("Newton's method on the equilibrium f(x, " + s.parameterName(0) + " = " +
                             formatValue(p.primary) + ") = 0",
                         tolerance, step, max_iterations);
}

EquilibriumPoint equilibriumPoint(const DynamicalSystem& s, const Vector& x, const Parameters& p) {
  Matrix j;
  (void)s.rhs(x, p, &j);
  EquilibriumPoint e;
  e.parameters = p;
  e.state = x;
  e.eigenvalues = detail::sortedEigenvalues(j);
  e.unstable = detail::countUnstable(e.eigenvalues);
  e.outputs = s.outputs(x, p);
  return e;
}

namespace {

using detail::ArcPoint;
using detail::ArcProblem;

Parameters parametersOf(const Vector& u, int n, const Parameters& base) {
  Parameters p = base;
  p.primary = u[n];
  return p;
}

ArcProblem equilibriumProblem(const DynamicalSystem& s, const Parameters& base, const Vector& weights) {
  const int n = s.dimension();
  ArcProblem problem;
  problem.weights = weights;
  problem.residual = [&s, base, n](const Vector& u, Matrix* jacobian) {
    const Parameters p = parametersOf(u, n, base);
    Matrix jx;
    const Vector f = s.rhs(u.head(n), p, jacobian ? &jx : nullptr);
    if (jacobian) {
      jacobian->resize(n, n + 1);
      jacobian->leftCols(n) = jx;
      jacobian->col(n) = s.parameterDerivative(u.head(n), p, 0);
    }
    return f;
  };
  return problem;
}

// A located special point between two branch points (a at arclength 0, b at ds).
struct Crossing {
  EquilibriumEvent event = EquilibriumEvent::kNone;
  std::complex<double> target;  // the crossing eigenvalue at b (Hopf)
};

Crossing findCrossing(const EquilibriumPoint& a, const EquilibriumPoint& b) {
  Crossing c;
  if (detail::countUnstableReal(a.eigenvalues) != detail::countUnstableReal(b.eigenvalues)) {
    c.event = EquilibriumEvent::kFold;
    return c;
  }
  if (detail::countUnstableComplex(a.eigenvalues) == detail::countUnstableComplex(b.eigenvalues)) return c;
  // The pair that crossed: a complex eigenvalue of b whose nearest eigenvalue at a has the other
  // sign of real part; the one nearest the axis if several did.
  double best = INFINITY;
  for (const auto& lb : b.eigenvalues) {
    if (!detail::isComplex(lb) || lb.imag() < 0) continue;
    const auto la = detail::nearest(a.eigenvalues, lb);
    if ((la.real() > 0) != (lb.real() > 0) && std::abs(lb.real()) < best) {
      best = std::abs(lb.real());
      c.event = EquilibriumEvent::kHopf;
      c.target = lb;
    }
  }
  return c;
}

}  // namespace

EquilibriumBranch continueEquilibria(const DynamicalSystem& s, const Vector& x0, const Parameters& p0,
                                     const ContinuationOptions& o) {
  o.validate();
  requireFinite("continuation.start", p0.primary);
  require(p0.primary >= o.parameter_min && p0.primary <= o.parameter_max, "continuation.start", p0.primary,
          "continuation.parameter_min (" + formatValue(o.parameter_min) + ") <= continuation.start <= continuation.parameter_max (" +
              formatValue(o.parameter_max) + ")");
  const int n = s.dimension();
  const Vector x_start = solveEquilibrium(s, x0, p0);
  Vector weights(n + 1);
  weights.head(n) = s.stateScale(p0).cwiseInverse();
  weights[n] = o.parameter_weight;
  const ArcProblem problem = equilibriumProblem(s, p0, weights);

  Vector u(n + 1);
  u << x_start, p0.primary;
  Matrix j;
  (void)problem.residual(u, &j);
  Vector guess = Vector::Zero(n + 1);
  guess[n] = o.direction / weights[n];
  Vector t = detail::branchTangent(j, weights, guess);

  EquilibriumBranch branch;
  branch.points.push_back(equilibriumPoint(s, x_start, p0));
  double ds = o.initial_step;
  const double range = o.parameter_max - o.parameter_min;
  double covered = 0;
  branch.end = BranchEnd::kMaxPoints;
  while (static_cast<int>(branch.points.size()) < o.max_points) {
    checkCancelled("equilibrium continuation");
    bool last = false;
    const double ds_try = detail::stepToBound(u[n], t[n], ds, o.parameter_min, o.parameter_max, o.min_step, last);
    std::optional<ArcPoint> next = detail::correctArc(problem, u, t, ds_try, o.newton_tolerance, o.max_newton_iterations);
    if (!next) {
      ds *= 0.5;
      if (ds < o.min_step) {
        branch.end = BranchEnd::kStepTooSmall;
        break;
      }
      continue;
    }
    const double pb = next->u[n];
    double step = ds_try;
    if (pb < o.parameter_min || pb > o.parameter_max) {
      // Land on the bound: the fraction of the step that reaches it, corrected there.
      const double bound = pb < o.parameter_min ? o.parameter_min : o.parameter_max;
      step = ds_try * (bound - u[n]) / (pb - u[n]);
      next = detail::correctArc(problem, u, t, step, o.newton_tolerance, o.max_newton_iterations);
      if (!next) {
        branch.end = BranchEnd::kParameterBound;
        break;
      }
      last = true;
    }
    EquilibriumPoint b = equilibriumPoint(s, next->u.head(n), parametersOf(next->u, n, p0));
    const EquilibriumPoint& a = branch.points.back();
    // Two pairs (or two real eigenvalues) crossing in one step are located one by one: a
    // shorter step separates them.
    constexpr double kSeparatingSteps = 16;  // halvings allowed: down to this many minimal steps
    if ((std::abs(detail::countUnstableComplex(a.eigenvalues) - detail::countUnstableComplex(b.eigenvalues)) > 2 ||
         std::abs(detail::countUnstableReal(a.eigenvalues) - detail::countUnstableReal(b.eigenvalues)) > 1) &&
        ds_try > kSeparatingSteps * o.min_step) {
      ds = 0.5 * ds_try;
      continue;
    }
    const Crossing c = findCrossing(a, b);
    if (c.event != EquilibriumEvent::kNone) {
      std::complex<double> target = c.target;
      std::optional<ArcPoint> located;
      auto psi = [&](const ArcPoint& pt) {
        Matrix jx;
        (void)s.rhs(pt.u.head(n), parametersOf(pt.u, n, p0), &jx);
        if (c.event == EquilibriumEvent::kFold) return jx.determinant();
        target = detail::nearest(detail::sortedEigenvalues(jx), target);
        return target.real();
      };
      auto psi_at = [&](double sigma) -> std::optional<double> {
        located = detail::correctArc(problem, u, t, sigma, o.newton_tolerance, o.max_newton_iterations);
        if (!located) return std::nullopt;
        return psi(*located);
      };
      Matrix ja;
      (void)s.rhs(a.state, a.parameters, &ja);
      const double psi_a = c.event == EquilibriumEvent::kFold ? ja.determinant()
                                                              : detail::nearest(a.eigenvalues, c.target).real();
      const double psi_b = psi(*next);
      target = c.target;
      if ((psi_a < 0) != (psi_b < 0)) {
        (void)detail::locateOnArc(psi_at, psi_a, step, psi_b, o.locate_tolerance, o.max_locate_iterations);
        if (located) {
          EquilibriumPoint sp = equilibriumPoint(s, located->u.head(n), parametersOf(located->u, n, p0));
          sp.event = c.event;
          if (c.event == EquilibriumEvent::kHopf) {
            sp.hopf_frequency_rad_s = std::abs(target.imag());
            sp.first_lyapunov = firstLyapunovCoefficient(s, sp.state, sp.parameters, sp.hopf_frequency_rad_s,
                                                         &sp.critical_vector_re, &sp.critical_vector_im);
          }
          branch.special.push_back(branch.points.size());
          branch.points.push_back(std::move(sp));
        }
      }
    }
    branch.points.push_back(std::move(b));
    covered = std::max(covered, std::abs(next->u[n] - p0.primary));
    u = next->u;
    t = next->tangent;
    ds = detail::nextStep(ds, next->iterations, o.max_step);
    reportProgress(std::min(covered, range), range, [&] {
      return "equilibria: " + s.parameterName(0) + " = " + formatValue(u[n]) + ", " +
             std::to_string(branch.points.size()) + " points, " + std::to_string(branch.special.size()) +
             " special";
    });
    if (last) {
      branch.end = BranchEnd::kParameterBound;
      break;
    }
  }
  return branch;
}

}  // namespace wheelset::continuation
