#pragma once
// An autonomous system x' = f(x, p1, p2) with two parameters, the object every continuation
// routine of this family works on: one-parameter branches vary p1 with p2 held, two-parameter
// curves of special points vary both. The Jacobian df/dx is the system's own (exact where it can
// be: the drive's comes from dual numbers); the parameter derivatives default to central
// differences, which the system may replace.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace wheelset::continuation {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

/// The two parameters' values; `primary` is the one a branch is continued in.
struct Parameters {
  double primary = 0;
  double secondary = 0;
};

class DynamicalSystem {
 public:
  virtual ~DynamicalSystem() = default;
  virtual int dimension() const = 0;
  /// f(x, p); when `jacobian` is given, also df/dx there (dimension x dimension). Thread-safe:
  /// continuation evaluates in parallel.
  virtual Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian = nullptr) const = 0;
  /// df/dp_primary (which = 0) or df/dp_secondary (which = 1) at (x, p): central differences
  /// with the step parameterStep(which, p).
  virtual Vector parameterDerivative(const Vector& x, const Parameters& p, int which) const;
  /// Step of the parameter differences: 1e-6 (1 + |p|) by default.
  virtual double parameterStep(int which, const Parameters& p) const;

  /// Named outputs of a state (e.g. the traction force), whose amplitudes over a cycle are
  /// reported (half peak-to-peak) and whose values at an equilibrium are. Default: the states.
  virtual std::vector<std::string> outputNames() const;
  virtual Vector outputs(const Vector& x, const Parameters& p) const;
  /// Typical size of each state's variation (the unit of the scaled unknowns the arclength and
  /// the Newton tolerances are measured in): ones by default.
  virtual Vector stateScale(const Parameters& p) const;
  /// Names of the parameters and the states, for reports (defaults: p1, p2, x0, x1, ...).
  virtual std::string parameterName(int which) const;
  virtual std::vector<std::string> stateNames() const;
};

/// Central-difference Jacobian of f in x (for systems without an exact one, and to test the
/// exact ones): step 1e-6 (1 + |x_k|) per column.
Matrix differenceJacobian(const DynamicalSystem& s, const Vector& x, const Parameters& p);

}  // namespace wheelset::continuation
