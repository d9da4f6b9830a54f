#pragma once
// A validated frequency grid in Hz: non-empty, finite, strictly increasing, every point > 0
// (the free wheelset has rigid modes, so its receptance is unbounded at 0 Hz).

#include <string>
#include <vector>

namespace wheelset {

class FrequencyGrid {
 public:
  /// Throws ValidationError naming `field` (and the index of the first bad point).
  explicit FrequencyGrid(std::vector<double> frequencies_hz, const std::string& field = "frequency_grid");
  /// n points from f_min to f_max inclusive, evenly spaced (n >= 2, 0 < f_min < f_max).
  static FrequencyGrid linear(double f_min_hz, double f_max_hz, int n);
  /// n points from f_min to f_max inclusive, geometrically spaced.
  static FrequencyGrid logarithmic(double f_min_hz, double f_max_hz, int n);

  const std::vector<double>& hz() const { return f_; }
  std::size_t size() const { return f_.size(); }
  double operator[](std::size_t i) const { return f_[i]; }

 private:
  std::vector<double> f_;
};

}  // namespace wheelset
