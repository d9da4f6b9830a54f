#include "wheelset/continuation/two_parameter.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <future>
#include <memory>
#include <numbers>

#include "arclength.hpp"
#include "shooting.hpp"
#include "spectrum.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/progress.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation {

using detail::ArcPoint;
using detail::ArcProblem;

namespace {

// A curve in (state, p1, p2): the problem is rebuilt at every accepted point (its references
// move with the curve); p1 and p2 are the unknowns at indices i1, i2.
struct CurveRun {
  std::function<ArcProblem(const Vector& reference)> problem_at;
  std::function<CurvePoint(const Vector& u)> point_of;
  std::function<void(const Vector& u)> accepted;  // updates the problems' references
  int i1 = 0, i2 = 0;
};

TwoParameterCurve runOneWay(const CurveRun& run, const TwoParameterOptions& o, Vector u, int direction,
                            const char* what) {
  const ContinuationOptions& c = o.curve;
  TwoParameterCurve curve;
  ArcProblem problem = run.problem_at(u);
  Matrix j;
  (void)problem.residual(u, &j);
  Vector guess = Vector::Zero(u.size());
  guess[run.i2] = direction / problem.weights[run.i2];
  Vector t = detail::branchTangent(j, problem.weights, guess);
  curve.points.push_back(run.point_of(u));
  double ds = c.initial_step;
  curve.end = BranchEnd::kMaxPoints;
  const double range = o.secondary_max - o.secondary_min;
  while (static_cast<int>(curve.points.size()) < c.max_points) {
    checkCancelled(what);
    const std::optional<ArcPoint> next = detail::correctArc(problem, u, t, ds, c.newton_tolerance, c.max_newton_iterations);
    if (!next) {
      ds *= 0.5;
      if (ds < c.min_step) {
        curve.end = BranchEnd::kStepTooSmall;
        break;
      }
      continue;
    }
    const double p1 = next->u[run.i1], p2 = next->u[run.i2];
    if (p1 < c.parameter_min || p1 > c.parameter_max || p2 < o.secondary_min || p2 > o.secondary_max) {
      curve.end = BranchEnd::kParameterBound;
      break;
    }
    u = next->u;
    t = next->tangent;
    run.accepted(u);
    problem = run.problem_at(u);
    curve.points.push_back(run.point_of(u));
    ds = detail::nextStep(ds, next->iterations, c.max_step);
    reportProgress(std::abs(p2 - curve.points.front().parameters.secondary), range, [&] {
      return std::string(what) + ": (" + formatValue(p1) + ", " + formatValue(p2) + "), " +
             std::to_string(curve.points.size()) + " points";
    });
  }
  return curve;
}

// Both ways from the start, joined into one curve ordered along it.
TwoParameterCurve runBothWays(const CurveRun& run, const TwoParameterOptions& o, const Vector& u0, const char* what) {
  const TwoParameterCurve down = runOneWay(run, o, u0, -1, what);
  run.accepted(u0);
  const TwoParameterCurve up = runOneWay(run, o, u0, +1, what);
  TwoParameterCurve joined;
  joined.points.assign(down.points.rbegin(), down.points.rend());
  joined.points.insert(joined.points.end(), up.points.begin() + 1, up.points.end());
  // The curve's end is the worse of its two ends' (a failed corrector before a bound).
  joined.end = down.end == BranchEnd::kStepTooSmall ? down.end : up.end;
  return joined;
}

void validateTwo(const TwoParameterOptions& o) {
  requireFinite("two_parameter.secondary_min", o.secondary_min);
  requireFinite("two_parameter.secondary_max", o.secondary_max);
  require(o.secondary_min < o.secondary_max, "two_parameter.secondary_max", o.secondary_max,
          "two_parameter.secondary_max > two_parameter.secondary_min (" + formatValue(o.secondary_min) + ")");
  o.curve.validate("two_parameter.curve");
}

}  // namespace

TwoParameterCurve continueHopfCurve(const DynamicalSystem& s, const EquilibriumPoint& hopf, const TwoParameterOptions& o) {
  validateTwo(o);
  require(hopf.event == EquilibriumEvent::kHopf, "two_parameter.start", hopf.parameters.primary, "the start is a Hopf point");
  const int n = s.dimension();
  Vector weights(n + 2);
  weights.head(n) = s.stateScale(hopf.parameters).cwiseInverse();
  weights[n] = weights[n + 1] = o.curve.parameter_weight;
  // The critical eigenvalue, tracked from point to point; the test function is its real part.
  auto target = std::make_shared<std::complex<double>>(0.0, hopf.hopf_frequency_rad_s);
  auto params = [n](const Vector& u) { return Parameters{u[n], u[n + 1]}; };
  auto critical = [&s, n, params, target](const Vector& u) {
    Matrix jx;
    (void)s.rhs(u.head(n), params(u), &jx);
    return detail::nearest(detail::sortedEigenvalues(jx), *target);
  };
  CurveRun run;
  run.i1 = n;
  run.i2 = n + 1;
  run.problem_at = [&s, n, weights, params, critical](const Vector&) {
    ArcProblem p;
    p.weights = weights;
    p.residual = [&s, n, weights, params, critical](const Vector& u, Matrix* j) {
      Matrix jx;
      const Parameters pp = params(u);
      Vector r(n + 1);
      r.head(n) = s.rhs(u.head(n), pp, j ? &jx : nullptr);
      r[n] = critical(u).real();
      if (j) {
        j->resize(n + 1, n + 2);
        j->topLeftCorner(n, n) = jx;
        j->block(0, n, n, 1) = s.parameterDerivative(u.head(n), pp, 0);
        j->block(0, n + 1, n, 1) = s.parameterDerivative(u.head(n), pp, 1);
        // Central differences of Re lambda_c, each unknown in its own scale.
        constexpr double kScaledStep = 1e-6;
        for (int k = 0; k < n + 2; ++k) {
          const double h = kScaledStep / weights[k];
          Vector up = u, down = u;
          up[k] += h;
          down[k] -= h;
          (*j)(n, k) = (critical(up).real() - critical(down).real()) / (2 * h);
        }
      }
      return r;
    };
    return p;
  };
  run.point_of = [&s, n, params, critical](const Vector& u) {
    CurvePoint c;
    c.parameters = params(u);
    c.state = u.head(n);
    c.frequency_rad_s = std::abs(critical(u).imag());
    c.first_lyapunov = firstLyapunovCoefficient(s, c.state, c.parameters, c.frequency_rad_s);
    return c;
  };
  run.accepted = [critical, target](const Vector& u) { *target = critical(u); };
  Vector u0(n + 2);
  u0 << hopf.state, hopf.parameters.primary, hopf.parameters.secondary;
  run.accepted(u0);
  return runBothWays(run, o, u0, "Hopf curve");
}

TwoParameterCurve continueCycleFoldCurve(const DynamicalSystem& s, const Cycle& fold, const TwoParameterOptions& o,
                                         const ShootingOptions& so) {
  validateTwo(o);
  require(fold.event == CycleEvent::kFold && !fold.segment_starts.empty(), "two_parameter.start", fold.parameters.primary,
          "the start is a located fold of cycles");
  const detail::ShootingLayout l =
      detail::layoutOf(s, so, fold.segment_starts.front(), fold.parameters, fold.period_s, fold.steps_per_period);
  const int n = l.n, m = l.m, nm = n * m;
  require(static_cast<int>(fold.segment_starts.size()) == m, "two_parameter.start", fold.parameters.primary,
          "the start cycle has the shooting options' segments");
  // Unknowns [x_0 .. x_{m-1}, T, p1, p2]; equations: the shooting residual with its phase
  // condition, and g = 0, g from the bordered system [A b; c' 0][v; g] = [0; 1] with A the
  // residual's Jacobian in (x, T): singular at a fold of cycles. Its gradient is -w' dA v
  // ([w; h] the transposed system's solution), i.e. the gradient of w' A(U) v, which central
  // differences of the full Jacobian along v give: two more variational integrations.
  const int size = nm + 3;
  Vector u0(size);
  for (int k = 0; k < m; ++k) u0.segment(k * n, n) = fold.segment_starts[static_cast<std::size_t>(k)];
  u0[nm] = fold.period_s;
  u0[nm + 1] = fold.parameters.primary;
  u0[nm + 2] = fold.parameters.secondary;
  Vector weights(size);
  const Vector inv_scale = s.stateScale(fold.parameters).cwiseInverse() / std::sqrt(static_cast<double>(m));
  for (int k = 0; k < m; ++k) weights.segment(k * n, n) = inv_scale;
  weights[nm] = 1.0 / fold.period_s;
  weights[nm + 1] = weights[nm + 2] = o.curve.parameter_weight;

  struct Reference {
    Vector point, direction;
    // Bordering vectors: the left and right singular vectors of A at the start, then the last
    // accepted point's w and v (g's zeros do not depend on them while the bordered matrix is
    // regular; fixed ones become nearly orthogonal to A's null vectors as the curve moves on,
    // and the bordered system singular).
    Vector b, c;
    Vector last_v, last_w;  // of the last evaluation
  };
  auto ref = std::make_shared<Reference>();
  auto params = [nm](const Vector& u) { return Parameters{u[nm + 1], u[nm + 2]}; };
  // The shooting residual and its Jacobian in all nm + 3 unknowns at U.
  auto full = [&s, l, nm, n, params, ref](const Vector& u, Matrix* j, bool parameter_columns = true) {
    const Parameters p = params(u);
    Matrix jr;
    const Vector r = detail::shootingResidual(s, l, u.head(nm + 2), p, ref->point, ref->direction, j ? &jr : nullptr);
    if (j && !parameter_columns) *j = jr.leftCols(nm + 1);
    if (j && parameter_columns) {
      j->resize(nm + 1, nm + 3);
      j->leftCols(nm + 2) = jr;
      j->col(nm + 2).setZero();
      for (int k = 0; k < l.m; ++k)
        j->block(k * n, nm + 2, n, 1) =
            detail::flowParameterDerivative(s, u.segment(k * n, n), p, 1, u[nm] / l.m, l.steps_per_segment);
    }
    return r;
  };
  auto bordered = [nm](const Matrix& a, const Vector& b, const Vector& c, Vector* v, Vector* w) {
    Matrix mb(nm + 2, nm + 2);
    mb.topLeftCorner(nm + 1, nm + 1) = a;
    mb.block(0, nm + 1, nm + 1, 1) = b;
    mb.block(nm + 1, 0, 1, nm + 1) = c.transpose();
    mb(nm + 1, nm + 1) = 0;
    Vector e = Vector::Zero(nm + 2);
    e[nm + 1] = 1;
    const Eigen::PartialPivLU<Matrix> lu(mb);
    const Vector vg = lu.solve(e);
    if (v) *v = vg.head(nm + 1);
    if (w) *w = Eigen::PartialPivLU<Matrix>(mb.transpose()).solve(e).head(nm + 1);
    return vg[nm + 1];
  };
  auto set_reference = [&s, n, params, ref](const Vector& u) {
    ref->point = u.head(n);
    ref->direction = s.rhs(ref->point, params(u));
  };
  set_reference(u0);
  {
    Matrix j;
    (void)full(u0, &j);
    Eigen::JacobiSVD<Matrix> svd(j.leftCols(nm + 1), Eigen::ComputeFullU | Eigen::ComputeFullV);
    ref->b = svd.matrixU().col(nm);
    ref->c = svd.matrixV().col(nm);
  }
  CurveRun run;
  run.i1 = nm + 1;
  run.i2 = nm + 2;
  run.problem_at = [&s, full, bordered, weights, ref, nm, size](const Vector&) {
    ArcProblem p;
    p.weights = weights;
    p.residual = [&s, full, bordered, weights, ref, nm, size](const Vector& u, Matrix* j) {
      Matrix jf;
      const Vector r = full(u, &jf);
      Vector v, w;
      const double g = bordered(jf.leftCols(nm + 1), ref->b, ref->c, &v, &w);
      ref->last_v = v;
      ref->last_w = w;
      Vector out(nm + 2);
      out.head(nm + 1) = r;
      out[nm + 1] = g;
      if (j) {
        j->resize(nm + 2, size);
        j->topRows(nm + 1) = jf;
        // d/dU (w' A(U) v). In the states and the period: A(U) v by central differences of the
        // residual along v (scaled step), whose Jacobian there is exact (variational). In the
        // parameters: w' (A(p + h) - A(p - h)) v / 2h with A exact at both, rather than the
        // difference along v of the residual's own parameter columns, which are differences
        // themselves (their round-off over the small step along v made Newton's method linear).
        constexpr double kScaledStep = 1e-5;
        Vector dir = Vector::Zero(size);
        dir.head(nm + 1) = v;
        const double eps = kScaledStep / std::max(dir.cwiseProduct(weights).norm(), 1e-300);
        std::vector<Vector> at = {u + eps * dir, u - eps * dir};
        double hp[2];
        for (int which = 0; which < 2; ++which) {
          hp[which] = s.parameterStep(which, Parameters{u[nm + 1], u[nm + 2]});
          Vector up = u, down = u;
          up[nm + 1 + which] += hp[which];
          down[nm + 1 + which] -= hp[which];
          at.push_back(up);
          at.push_back(down);
        }
        // Six independent Jacobians: half on a second thread (the caller's cancellation token
        // with it), the machine's two cores busy.
        std::vector<Matrix> ja(at.size());
        const CancellationToken* token = currentCancellation();
        auto second = std::async(std::launch::async, [&] {
          const CancellationScope scope(token);
          for (std::size_t k = 1; k < at.size(); k += 2) (void)full(at[k], &ja[k], false);
        });
        try {
          for (std::size_t k = 0; k < at.size(); k += 2) (void)full(at[k], &ja[k], false);
        } catch (...) {
          second.wait();
          throw;
        }
        second.get();
        j->row(nm + 1).setZero();
        j->block(nm + 1, 0, 1, nm + 1) = -((ja[0] - ja[1]).transpose() * w).transpose() / (2 * eps);
        for (int which = 0; which < 2; ++which)
          (*j)(nm + 1, nm + 1 + which) = -w.dot((ja[2 + 2 * which] - ja[3 + 2 * which]) * v) / (2 * hp[which]);
      }
      return out;
    };
    return p;
  };
  run.point_of = [&s, l, nm, n, params](const Vector& u) {
    CurvePoint c;
    c.parameters = params(u);
    c.period_s = u[nm];
    c.frequency_rad_s = 2 * std::numbers::pi / c.period_s;
    c.state = u.head(n);
    Cycle cyc;
    cyc.parameters = c.parameters;
    cyc.period_s = c.period_s;
    cyc.steps_per_period = l.steps_per_segment * l.m;
    for (int k = 0; k < l.m; ++k) cyc.segment_starts.push_back(u.segment(k * n, n));
    const OrbitSamples orbit = sampleOrbit(s, cyc);
    Vector lo = s.outputs(orbit.states.front(), c.parameters), hi = lo;
    for (const auto& x : orbit.states) {
      const Vector y = s.outputs(x, c.parameters);
      lo = lo.cwiseMin(y);
      hi = hi.cwiseMax(y);
    }
    c.output_amplitudes = 0.5 * (hi - lo);
    return c;
  };
  const Vector b0 = ref->b, c0 = ref->c;
  run.accepted = [set_reference, ref, u0, b0, c0](const Vector& u) {
    set_reference(u);
    if (u == u0) {  // the second half of the curve starts again from the start's vectors
      ref->b = b0;
      ref->c = c0;
    } else if (ref->last_v.size() && ref->last_v.allFinite() && ref->last_w.allFinite() && ref->last_v.norm() > 0 &&
        ref->last_w.norm() > 0) {
      ref->c = ref->last_v.normalized();
      ref->b = ref->last_w.normalized();
    }
  };
  return runBothWays(run, o, u0, "fold-of-cycles curve");
}

}  // namespace wheelset::continuation
