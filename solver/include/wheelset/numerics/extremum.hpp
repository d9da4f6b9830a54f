#pragma once
// Location of the largest or smallest value of a function of a positive variable (a frequency,
// a creepage) in an interval: a scan on a logarithmic grid, then golden-section refinement in
// the cells around the best scan point. For response peaks, anti-resonances and the adhesion
// limit; the scan must be fine enough to separate neighbouring extrema.

#include <functional>

namespace wheelset {

/// Abscissa of the extremum of g on [lo, hi]: 0 < lo < hi, scan_points >= 3, tolerance > 0
/// (absolute, in the variable's unit); throws ValidationError naming the bad argument.
double locateExtremum(const std::function<double(double)>& g, double lo, double hi, bool find_max,
                      int scan_points = 400, double tolerance = 1e-4);

}  // namespace wheelset
