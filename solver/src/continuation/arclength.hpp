#pragma once
// Pseudo-arclength machinery shared by the equilibrium, cycle and two-parameter continuations:
// an underdetermined system r(U) = 0 of size-1 equations in `size` unknowns, measured in the
// weighted norm |W dU| (W: one weight per unknown, the inverse of its typical size).

#include <functional>
#include <optional>

#include "wheelset/continuation/dynamical_system.hpp"

namespace wheelset::continuation::detail {

struct ArcProblem {
  /// r(U) (size-1) and, when `jacobian` is given, dr/dU ((size-1) x size).
  std::function<Vector(const Vector& u, Matrix* jacobian)> residual;
  Vector weights;  // W, size
};

struct ArcPoint {
  Vector u;
  Vector tangent;   // unit in the weighted norm, oriented along the branch
  Matrix jacobian;  // dr/dU at u
  int iterations = 0;
};

/// Unit tangent (weighted norm) of the branch at u with Jacobian j, oriented like `previous`.
Vector branchTangent(const Matrix& j, const Vector& weights, const Vector& previous);

/// Newton's method on [r(U); t0' W^2 (U - u0) - ds] = 0 from u0 + ds t0. Empty without
/// convergence (|W dU| < tolerance) in max_iterations, or when the residual is not finite.
std::optional<ArcPoint> correctArc(const ArcProblem& p, const Vector& u0, const Vector& t0, double ds, double tolerance,
                                   int max_iterations);

/// Illinois regula falsi on a test function psi(sigma) of the arclength sigma from a branch
/// point, bracketed by psi(0) = psi_a and psi(ds) = psi_b of opposite signs; `point(sigma)` corrects
/// the branch there and returns psi (nullopt when the corrector fails). Returns the sigma found.
double locateOnArc(const std::function<std::optional<double>(double sigma)>& psi_at, double psi_a, double ds,
                   double psi_b, double tolerance, int max_iterations);

/// The step that takes the predictor p + ds tp to (1e-4 of the range inside) the nearer bound of [lo, hi] when it would
/// leave it (the model may not exist beyond it: a negative damping degree), `last` then true;
/// ds otherwise.
double stepToBound(double p, double tp, double ds, double lo, double hi, double min_step, bool& last);

/// Step control: grow after an easy correction, shrink after a hard one.
double nextStep(double ds, int iterations, double max_step);

}  // namespace wheelset::continuation::detail
