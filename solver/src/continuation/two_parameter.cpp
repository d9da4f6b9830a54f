#include "wheelset/continuation/two_parameter.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <functional>
#include <future>
#include <memory>
#include <numbers>
#include <vector>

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
  /// The tangent t at u for the problem with the moved references (none: t itself).
  std::function<Vector(const Vector& u, const Vector& t)> retangent;
  /// The size of the cycles at u (fold curves; none for the Hopf curve).
  std::function<double(const Vector& u)> amplitude;
  int i1 = 0, i2 = 0;
};

// A turn of a fold curve with cycles this small against the curve's largest (scaled state
// amplitude) is at a Bautin point (the amplitude there is zero, the points around it a step
// away: on the drive's curve at kappa 4.04, 10.7 kN of traction against 296 kN at the start).
constexpr double kTurnAtBautin = 0.1;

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
  double largest = run.amplitude ? run.amplitude(u) : 0;
  double ds = c.initial_step;
  curve.end = BranchEnd::kMaxPoints;
  const double range = o.secondary_max - o.secondary_min;
  while (static_cast<int>(curve.points.size()) < c.max_points) {
    checkCancelled(what);
    // A predictor beyond a bound is shortened to land just inside it.
    bool last = false;
    double step = detail::stepToBound(u[run.i2], t[run.i2], ds, o.secondary_min, o.secondary_max, c.min_step, last);
    step = detail::stepToBound(u[run.i1], t[run.i1], step, c.parameter_min, c.parameter_max, c.min_step, last);
    if (last && step <= c.min_step) {  // at the bound already (a start on it)
      curve.end = BranchEnd::kParameterBound;
      break;
    }
    std::optional<ArcPoint> next = detail::correctArc(problem, u, t, step, c.newton_tolerance, c.max_newton_iterations);
    if (!next) {
      ds *= 0.5;
      if (ds < c.min_step) {
        curve.end = BranchEnd::kStepTooSmall;
        break;
      }
      continue;
    }
    auto outside = [&](const ArcPoint& a) {
      const double p1 = a.u[run.i1], p2 = a.u[run.i2];
      return p1 < c.parameter_min || p1 > c.parameter_max || p2 < o.secondary_min || p2 > o.secondary_max;
    };
    if (outside(*next)) {
      // The corrector carried the point across a bound the predictor stayed inside: the step
      // scaled to the bound in the second parameter (the one the curve is continued in).
      const double b = next->u[run.i2] < o.secondary_min ? o.secondary_min : o.secondary_max;
      const double moved = next->u[run.i2] - u[run.i2];
      if (moved != 0 && (b - u[run.i2]) / moved > 0 && (b - u[run.i2]) / moved < 1) {
        next = detail::correctArc(problem, u, t, step * (b - u[run.i2]) / moved, c.newton_tolerance,
                                  c.max_newton_iterations);
        last = true;
      } else {
        next.reset();
      }
      if (!next || outside(*next)) {
        curve.end = BranchEnd::kParameterBound;
        break;
      }
    }
    const double p1 = next->u[run.i1], p2 = next->u[run.i2];
    // A fold curve that turns in p2 with small cycles has arrived at the Hopf curve (a Bautin
    // point: the fold of cycles is born there at zero amplitude); beyond it the curve retraces
    // itself (its cycles phase-shifted): it ends at the point before the turn.
    if (run.amplitude) {
      const double a = run.amplitude(next->u);
      largest = std::max(largest, a);
      if ((t[run.i2] > 0) != (next->tangent[run.i2] > 0) && a < kTurnAtBautin * largest) {
        curve.end = BranchEnd::kAtEquilibrium;
        break;
      }
    }
    u = next->u;
    t = next->tangent;
    run.accepted(u);
    if (run.retangent) t = run.retangent(u, t);
    problem = run.problem_at(u);
    curve.points.push_back(run.point_of(u));
    ds = detail::nextStep(ds, next->iterations, c.max_step);
    reportProgress(std::abs(p2 - curve.points.front().parameters.secondary), range, [&] {
      return std::string(what) + ": (" + formatValue(p1) + ", " + formatValue(p2) + "), " +
             std::to_string(curve.points.size()) + " points";
    });
    // The corrector moves the point off the predictor's (the curve bends over a long step): the
    // curve ends once a point lies on a bound (within kAtBound of its range), else it steps again.
    constexpr double kAtBound = 1e-3;
    const double range1 = c.parameter_max - c.parameter_min;
    const bool on_bound = std::min(p2 - o.secondary_min, o.secondary_max - p2) <= kAtBound * range ||
                          std::min(p1 - c.parameter_min, c.parameter_max - p1) <= kAtBound * range1;
    if (last && on_bound) {
      curve.end = BranchEnd::kParameterBound;
      break;
    }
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
  // The curve's end: a failed corrector on either side, else an arrival at a Bautin point, else
  // the second side's.
  auto either = [&](BranchEnd e) { return down.end == e || up.end == e; };
  joined.end = either(BranchEnd::kStepTooSmall)    ? BranchEnd::kStepTooSmall
               : either(BranchEnd::kAtEquilibrium) ? BranchEnd::kAtEquilibrium
                                                   : up.end;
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

CycleFoldSystem::CycleFoldSystem(const DynamicalSystem& s, const Cycle& fold, const ShootingOptions& so,
                                 double parameter_weight)
    : s_(s) {
  require(fold.event == CycleEvent::kFold && !fold.segment_starts.empty(), "two_parameter.start", fold.parameters.primary,
          "the start is a located fold of cycles");
  const detail::ShootingLayout l =
      detail::layoutOf(s, so, fold.segment_starts.front(), fold.parameters, fold.period_s, fold.steps_per_period);
  n_ = l.n;
  m_ = l.m;
  steps_per_segment_ = l.steps_per_segment;
  const int n = n_, m = m_, nm = n * m;
  require(static_cast<int>(fold.segment_starts.size()) == m, "two_parameter.start", fold.parameters.primary,
          "the start cycle has the shooting options' segments");
  start_.resize(size());
  for (int k = 0; k < m; ++k) start_.segment(k * n, n) = fold.segment_starts[static_cast<std::size_t>(k)];
  start_[nm] = fold.period_s;
  start_[nm + 1] = fold.parameters.primary;
  start_[nm + 2] = fold.parameters.secondary;
  weights_.resize(size());
  const Vector inv_scale = s.stateScale(fold.parameters).cwiseInverse() / std::sqrt(static_cast<double>(m));
  for (int k = 0; k < m; ++k) weights_.segment(k * n, n) = inv_scale;
  weights_[nm] = 1.0 / fold.period_s;
  weights_[nm + 1] = weights_[nm + 2] = parameter_weight;
  setPhase(start_);
  // Bordering vectors: the left and right singular vectors of A at the start, then the last
  // accepted point's w and v (g's zeros do not depend on them while the bordered matrix is
  // regular; fixed ones become nearly orthogonal to A's null vectors as the curve moves on,
  // and the bordered system singular).
  Matrix j;
  (void)shooting(start_, &j, false);
  Eigen::JacobiSVD<Matrix> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  b0_ = b_ = svd.matrixU().col(nm);
  c0_ = c_ = svd.matrixV().col(nm);
}

Vector CycleFoldSystem::shooting(const Vector& u, Matrix* j, bool parameter_columns) const {
  const detail::ShootingLayout l{n_, m_, steps_per_segment_};
  const int n = n_, nm = n_ * m_;
  const Parameters p{u[nm + 1], u[nm + 2]};
  Matrix jr;
  const Vector r = detail::shootingResidual(s_, l, u.head(nm + 2), p, phase_point_, phase_direction_, j ? &jr : nullptr);
  if (j && !parameter_columns) *j = jr.leftCols(nm + 1);
  if (j && parameter_columns) {
    j->resize(nm + 1, nm + 3);
    j->leftCols(nm + 2) = jr;
    j->col(nm + 2).setZero();
    for (int k = 0; k < m_; ++k)
      j->block(k * n, nm + 2, n, 1) =
          detail::flowParameterDerivative(s_, u.segment(k * n, n), p, 1, u[nm] / m_, steps_per_segment_);
  }
  return r;
}

double CycleFoldSystem::bordered(const Matrix& a, Vector* v, Vector* w) const {
  const int nm = n_ * m_;
  Matrix mb(nm + 2, nm + 2);
  mb.topLeftCorner(nm + 1, nm + 1) = a;
  mb.block(0, nm + 1, nm + 1, 1) = b_;
  mb.block(nm + 1, 0, 1, nm + 1) = c_.transpose();
  mb(nm + 1, nm + 1) = 0;
  Vector e = Vector::Zero(nm + 2);
  e[nm + 1] = 1;
  const Eigen::PartialPivLU<Matrix> lu(mb);
  const Vector vg = lu.solve(e);
  if (v) *v = vg.head(nm + 1);
  if (w) *w = Eigen::PartialPivLU<Matrix>(mb.transpose()).solve(e).head(nm + 1);
  return vg[nm + 1];
}

Vector CycleFoldSystem::residual(const Vector& u, Matrix* j) {
  const int nm = n_ * m_;
  Matrix jf;
  // d/dU (w' A(U) v), the fold condition's row. In the parameters: w' (A(p + h) - A(p)) v / h
  // with A exact at both (the parameter steps' truncation, ~1e-6 relative, is far below what
  // Newton's method notices), rather than the difference along v of the residual's own
  // parameter columns, which are differences themselves (their round-off over the small step
  // along v made Newton's method linear). A(p + h) needs no v: both run on a second thread (the
  // caller's cancellation token with it) while this one integrates the residual at U.
  double hp[2];
  std::vector<Vector> at;
  for (int which = 0; which < 2 && j; ++which) {
    hp[which] = s_.parameterStep(which, Parameters{u[nm + 1], u[nm + 2]});
    Vector up = u;
    up[nm + 1 + which] += hp[which];
    at.push_back(up);
  }
  std::vector<Matrix> ja(4);
  const CancellationToken* token = currentCancellation();
  auto inParallel = [&](const std::function<void()>& here, const std::function<void()>& there) {
    auto second = std::async(std::launch::async, [&] {
      const CancellationScope scope(token);
      there();
    });
    try {
      here();
    } catch (...) {
      second.wait();
      throw;
    }
    second.get();
  };
  Vector r;
  if (j)
    inParallel([&] { r = shooting(u, &jf, true); },
               [&] { for (int k = 0; k < 2; ++k) (void)shooting(at[k], &ja[2 + k], false); });
  else
    r = shooting(u, &jf, true);
  Vector v, w;
  const double g = bordered(jf.leftCols(nm + 1), &v, &w);
  last_v_ = v;
  last_w_ = w;
  Vector out(nm + 2);
  out.head(nm + 1) = r;
  out[nm + 1] = g;
  if (!j) return out;
  j->resize(nm + 2, size());
  j->topRows(nm + 1) = jf;
  // In the states and the period: A(U) v by central differences of the residual along v (scaled
  // step), whose Jacobian there is exact (variational), one on each thread.
  constexpr double kScaledStep = 1e-5;
  Vector dir = Vector::Zero(size());
  dir.head(nm + 1) = v;
  const double eps = kScaledStep / std::max(dir.cwiseProduct(weights_).norm(), 1e-300);
  const Vector up = u + eps * dir, down = u - eps * dir;
  inParallel([&] { (void)shooting(up, &ja[0], false); }, [&] { (void)shooting(down, &ja[1], false); });
  j->row(nm + 1).setZero();
  j->block(nm + 1, 0, 1, nm + 1) = -((ja[0] - ja[1]).transpose() * w).transpose() / (2 * eps);
  const Matrix a = jf.leftCols(nm + 1);
  for (int which = 0; which < 2; ++which)
    (*j)(nm + 1, nm + 1 + which) = -w.dot((ja[2 + which] - a) * v) / hp[which];
  return out;
}

Vector CycleFoldSystem::shift(const Vector& u) const {
  const int n = n_, nm = n_ * m_;
  const Parameters p{u[nm + 1], u[nm + 2]};
  Vector d = Vector::Zero(size());
  for (int k = 0; k < m_; ++k) d.segment(k * n, n) = s_.rhs(u.segment(k * n, n), p);
  return d;
}

void CycleFoldSystem::setPhase(const Vector& u) {
  // Not Poincaré's condition f(x̂_0)·(x_0 - x̂_0) = 0 on x_0 alone (the cycle branches'): in the
  // weighted norm the arclength measures, that plane fixes the phase so weakly on the drive's
  // stick-slip cycles that the curve's tangent was ~90 % a slide of the segment starts along the
  // orbit, whose sign and size depend on the plane: after each move of it the tangent was wrong
  // by O(1) (the corrector refused every step), and re-oriented it flipped (the curve retraced
  // itself). Here the change of all the segment starts is orthogonal, in the weighted norm, to
  // the reference's phase shift [f(x̂_0) .. f(x̂_{m-1})]: the discrete form of AUTO's integral
  // phase condition, the phase nearest the reference's, and a tangent free of any slide.
  const int nm = n_ * m_;
  phase_point_ = u.head(nm);
  const Vector f = shift(u).head(nm);
  phase_direction_ = f.cwiseProduct(weights_.head(nm)).cwiseProduct(weights_.head(nm));
  // The row scaled like f(x_0), as the shooting rows' Poincaré condition (g's scale is the bordered system's).
  phase_direction_ *= f.head(n_).norm() / phase_direction_.norm();
}

Vector CycleFoldSystem::phaseTangent(const Vector& u, const Vector& t) const {
  const int np = static_cast<int>(phase_direction_.size());
  const Vector d = shift(u);
  const double along = phase_direction_.dot(d.head(np));
  Vector out = t - (phase_direction_.dot(t.head(np)) / along) * d;
  return out / out.cwiseProduct(weights_).norm();
}

void CycleFoldSystem::accept(const Vector& u) {
  setPhase(u);
  if (last_v_.size() && last_v_.allFinite() && last_w_.allFinite() && last_v_.norm() > 0 && last_w_.norm() > 0) {
    c_ = last_v_.normalized();
    b_ = last_w_.normalized();
  }
}

void CycleFoldSystem::restart() {
  setPhase(start_);
  b_ = b0_;
  c_ = c0_;
}

Cycle CycleFoldSystem::cycle(const Vector& u) const {
  const int nm = n_ * m_;
  Cycle c;
  c.parameters = Parameters{u[nm + 1], u[nm + 2]};
  c.period_s = u[nm];
  c.steps_per_period = steps_per_segment_ * m_;
  for (int k = 0; k < m_; ++k) c.segment_starts.push_back(u.segment(k * n_, n_));
  return c;
}

double CycleFoldSystem::scaledAmplitude(const Vector& u) const {
  Cycle c = cycle(u);
  const OrbitSamples orbit = sampleOrbit(s_, c);
  Vector lo = orbit.states.front(), hi = lo;
  for (const auto& x : orbit.states) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  c.state_amplitudes = 0.5 * (hi - lo);
  return detail::scaledAmplitude(s_, c);
}

CurvePoint CycleFoldSystem::point(const Vector& u) const {
  const Cycle cyc = cycle(u);
  CurvePoint c;
  c.parameters = cyc.parameters;
  c.period_s = cyc.period_s;
  c.frequency_rad_s = 2 * std::numbers::pi / c.period_s;
  c.state = u.head(n_);
  const OrbitSamples orbit = sampleOrbit(s_, cyc);
  Vector lo = s_.outputs(orbit.states.front(), c.parameters), hi = lo;
  for (const auto& x : orbit.states) {
    const Vector y = s_.outputs(x, c.parameters);
    lo = lo.cwiseMin(y);
    hi = hi.cwiseMax(y);
  }
  c.output_amplitudes = 0.5 * (hi - lo);
  return c;
}

TwoParameterCurve continueCycleFoldCurve(const DynamicalSystem& s, const Cycle& fold, const TwoParameterOptions& o,
                                         const ShootingOptions& so) {
  validateTwo(o);
  auto system = std::make_shared<CycleFoldSystem>(s, fold, so, o.curve.parameter_weight);
  const Vector weights = system->weights();
  CurveRun run;
  run.i1 = system->primaryIndex();
  run.i2 = system->secondaryIndex();
  run.problem_at = [system, weights](const Vector&) {
    ArcProblem p;
    p.weights = weights;
    p.residual = [system](const Vector& u, Matrix* j) { return system->residual(u, j); };
    return p;
  };
  run.point_of = [system](const Vector& u) { return system->point(u); };
  const Vector u0 = system->start();
  run.accepted = [system, u0](const Vector& u) {
    if (u == u0)
      system->restart();  // the second half of the curve starts again from the start's references
    else
      system->accept(u);
  };
  // The corrector's tangent satisfies the phase condition of the references it was computed
  // with; moved to the accepted point, the condition asks for a slightly different phase.
  run.retangent = [system](const Vector& u, const Vector& t) { return system->phaseTangent(u, t); };
  run.amplitude = [system](const Vector& u) { return system->scaledAmplitude(u); };
  return runBothWays(run, o, u0, "fold-of-cycles curve");
}

}  // namespace wheelset::continuation
