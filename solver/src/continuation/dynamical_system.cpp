#include "wheelset/continuation/dynamical_system.hpp"

#include <cmath>

#include "parameter_difference.hpp"

namespace wheelset::continuation {

double DynamicalSystem::parameterStep(int, const Parameters& p) const {
  // Central differences: truncation ~ h^2 f''', round-off ~ eps / h; 1e-6 relative balances them
  // for smooth models to ~1e-10 relative derivatives.
  constexpr double kRelativeStep = 1e-6;
  return kRelativeStep * (1.0 + std::abs(p.primary));
}

Vector DynamicalSystem::parameterDerivative(const Vector& x, const Parameters& p, int which) const {
  const double h = parameterStep(which, p);
  auto at = [&](double k) {
    Parameters q = p;
    (which == 0 ? q.primary : q.secondary) += k * h;
    return rhs(x, q);
  };
  return detail::parameterDifference(at, h);
}

std::vector<std::string> DynamicalSystem::outputNames() const { return stateNames(); }

Vector DynamicalSystem::outputs(const Vector& x, const Parameters&) const { return x; }

Vector DynamicalSystem::stateScale(const Parameters&) const { return Vector::Ones(dimension()); }

std::string DynamicalSystem::parameterName(int which) const { return which == 0 ? "p1" : "p2"; }

std::vector<std::string> DynamicalSystem::stateNames() const {
  std::vector<std::string> names;
  for (int k = 0; k < dimension(); ++k) {
    std::string name(1, 'x');  // appended, not "x" + ...: GCC 12's -Wrestrict misfires on that
    name += std::to_string(k);
    names.push_back(std::move(name));
  }
  return names;
}

Matrix differenceJacobian(const DynamicalSystem& s, const Vector& x, const Parameters& p) {
  constexpr double kRelativeStep = 1e-6;  // central differences, as parameterDerivative
  const int n = s.dimension();
  Matrix j(n, n);
  for (int k = 0; k < n; ++k) {
    const double h = kRelativeStep * (1.0 + std::abs(x[k]));
    Vector up = x, down = x;
    up[k] += h;
    down[k] -= h;
    j.col(k) = (s.rhs(up, p) - s.rhs(down, p)) / (2.0 * h);
  }
  return j;
}

}  // namespace wheelset::continuation
