#include "wheelset/numerics/frequency_grid.hpp"

#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

FrequencyGrid::FrequencyGrid(std::vector<double> f, const std::string& field) : f_(std::move(f)) {
  if (f_.empty()) throw ValidationError(field + ".size", "0", field + " has at least one point");
  for (std::size_t i = 0; i < f_.size(); ++i) {
    const std::string name = indexedField(field, i);
    requirePositive(name, f_[i]);
    if (i > 0) requireLess(indexedField(field, i - 1), f_[i - 1], name, f_[i]);
  }
}

FrequencyGrid FrequencyGrid::linear(double f_min, double f_max, int n) {
  requirePositive("f_min", f_min);
  requireLess("f_min", f_min, "f_max", f_max);
  requireFinite("f_max", f_max);
  require(n >= 2, "points", n, "points >= 2");
  std::vector<double> f(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = f_min + (f_max - f_min) * i / (n - 1);
  return FrequencyGrid(std::move(f));
}

FrequencyGrid FrequencyGrid::logarithmic(double f_min, double f_max, int n) {
  requirePositive("f_min", f_min);
  requireLess("f_min", f_min, "f_max", f_max);
  requireFinite("f_max", f_max);
  require(n >= 2, "points", n, "points >= 2");
  std::vector<double> f(static_cast<std::size_t>(n));
  const double r = std::log(f_max / f_min);
  for (int i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = f_min * std::exp(r * i / (n - 1));
  f.back() = f_max;
  return FrequencyGrid(std::move(f));
}

}  // namespace wheelset
