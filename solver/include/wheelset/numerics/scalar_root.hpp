#pragma once
// Scalar root finding with checked convergence. Every iteration in the solver either reaches
// its stated tolerance or throws ConvergenceError saying what did not converge, the tolerance
// asked for, what was reached and after how many iterations.

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wheelset/numerics/numerical_error.hpp"

namespace wheelset {

/// An iteration that stopped without reaching its tolerance. Not a user-input error: the inputs
/// were valid but the numerical method failed (report it, never return the unconverged value).
/// A NumericalError (numerical_error.hpp), so that one catch serves every numerical failure.
class ConvergenceError : public NumericalError {
 public:
  ConvergenceError(std::string what_iterated, double tolerance, double reached, int iterations);
  /// For a library method that reports failure without a tolerance (e.g. Eigen's QR).
  explicit ConvergenceError(std::string what_iterated);
  const std::string& iteration() const { return what_; }

 private:
  std::string what_;
};

/// Root of g on [lo, hi], g(lo) and g(hi) of opposite sign (or one of them zero): Illinois
/// regula falsi, which keeps the bracket and converges superlinearly for smooth g. Stops when
/// the bracket is narrower than x_tolerance (absolute) or g is exactly zero. Throws
/// NumericalError if the ends do not bracket a sign change or g is not finite there,
/// ConvergenceError after max_iterations.
double bracketedRoot(const std::function<double(double)>& g, double lo, double hi, double x_tolerance,
                     std::string_view what, int max_iterations = 200);

}  // namespace wheelset
