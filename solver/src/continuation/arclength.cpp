#include "arclength.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation::detail {

Vector branchTangent(const Matrix& j, const Vector& weights, const Vector& previous) {
  const int n = static_cast<int>(weights.size());
  // [J; previous' W^2] t = [0; 1]: the null direction of J, on previous's side. Scaled unknowns
  // (y = W t) keep the system's columns comparable.
  Matrix a(n, n);
  a.topRows(n - 1) = j * weights.cwiseInverse().asDiagonal();
  a.row(n - 1) = (previous.cwiseProduct(weights)).transpose();
  Vector rhs = Vector::Zero(n);
  rhs[n - 1] = 1.0;
  Vector y = a.colPivHouseholderQr().solve(rhs);
  if (!y.allFinite() || y.norm() == 0) {
    // previous is orthogonal to the null space (a first step): take the null vector itself.
    Eigen::FullPivLU<Matrix> lu(j * weights.cwiseInverse().asDiagonal());
    y = lu.kernel().col(0);
  }
  y /= y.norm();
  Vector t = y.cwiseQuotient(weights);
  if (t.cwiseProduct(weights).dot(previous.cwiseProduct(weights)) < 0) t = -t;
  return t;
}

std::optional<ArcPoint> correctArc(const ArcProblem& p, const Vector& u0, const Vector& t0, double ds, double tolerance,
                                   int max_iterations) {
  const int n = static_cast<int>(p.weights.size());
  const Vector w2t = t0.cwiseProduct(p.weights).cwiseProduct(p.weights);
  Vector u = u0 + ds * t0;
  Matrix j;
  for (int it = 1; it <= max_iterations; ++it) {
    Vector r;
    try {
      r = p.residual(u, &j);
    } catch (const ValidationError&) {
      return std::nullopt;  // the iterate left the model's domain (e.g. a negative damping degree)
    }
    if (!r.allFinite() || !j.allFinite()) return std::nullopt;
    Matrix a(n, n);
    a.topRows(n - 1) = j * p.weights.cwiseInverse().asDiagonal();
    a.row(n - 1) = w2t.cwiseQuotient(p.weights).transpose();
    Vector b(n);
    b.head(n - 1) = -r;
    b[n - 1] = -(w2t.dot(u - u0) - ds);
    const Vector dy = a.partialPivLu().solve(b);  // scaled update W dU
    if (!dy.allFinite()) return std::nullopt;
    u += dy.cwiseQuotient(p.weights);
    // A corrector that wanders farther from the predictor than the step itself has jumped (to
    // another branch, or to another crossing of the orbit with the phase plane): refuse it.
    if ((u - u0 - ds * t0).cwiseProduct(p.weights).norm() > std::max(ds, tolerance)) return std::nullopt;
    if (dy.norm() < tolerance) {
      ArcPoint out;
      out.u = u;
      // The Jacobian of the last iterate, |W dU| < tolerance away: evaluating it again at u
      // would cost a variational integration per cycle and change the tangent by ~tolerance.
      out.jacobian = j;
      out.tangent = branchTangent(out.jacobian, p.weights, t0);
      out.iterations = it;
      return out;
    }
  }
  return std::nullopt;
}

double locateOnArc(const std::function<std::optional<double>(double)>& psi_at, double psi_a, double ds, double psi_b,
                   double tolerance, int max_iterations) {
  double lo = 0, hi = ds, f_lo = psi_a, f_hi = psi_b;
  int side = 0;
  double sigma = 0.5 * ds;
  for (int it = 0; it < max_iterations; ++it) {
    sigma = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(sigma > lo && sigma < hi)) sigma = 0.5 * (lo + hi);
    const std::optional<double> f = psi_at(sigma);
    if (!f) {  // the corrector failed there: bisect instead
      sigma = 0.5 * (lo + hi);
      const std::optional<double> g = psi_at(sigma);
      if (!g) break;
      ((*g < 0) == (f_lo < 0) ? lo : hi) = sigma;
      ((*g < 0) == (f_lo < 0) ? f_lo : f_hi) = *g;
      continue;
    }
    if (*f == 0 || (hi - lo) < tolerance * std::abs(ds)) break;
    if ((*f < 0) == (f_lo < 0)) {
      lo = sigma;
      f_lo = *f;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = sigma;
      f_hi = *f;
      if (side == +1) f_lo *= 0.5;
      side = +1;
    }
    if (std::abs(hi - lo) < tolerance * std::abs(ds)) break;
  }
  return sigma;
}

double stepToBound(double p, double tp, double ds, double lo, double hi, double min_step, bool& last) {
  const double predicted = p + ds * tp;
  if (predicted >= lo && predicted <= hi) return ds;
  last = true;
  // Just inside the bound: a corrector that lands exactly on it may step across by round-off,
  // where the model may refuse the parameter.
  constexpr double kInside = 1e-4;  // of the range
  const double bound = predicted < lo ? lo + kInside * (hi - lo) : hi - kInside * (hi - lo);
  return std::max(ds * (bound - p) / (predicted - p), min_step);
}

double nextStep(double ds, int iterations, double max_step) {
  // Easy corrections (<= 3 Newton steps) let the step grow by half; hard ones (>= 6) halve it.
  if (iterations <= 3) return std::min(1.5 * ds, max_step);
  if (iterations >= 6) return 0.5 * ds;
  return ds;
}

}  // namespace wheelset::continuation::detail
