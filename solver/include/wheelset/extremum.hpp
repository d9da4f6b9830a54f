#pragma once
// Location of the largest or smallest value of a function of frequency in a band: a scan on
// a logarithmic grid, then golden-section refinement in the cells around the best scan point.
// For response peaks and anti-resonances; the scan must be fine enough to separate them.

#include <functional>

namespace wheelset {

/// Frequency (Hz) of the extremum of g on [f_lo, f_hi]. 0 < f_lo < f_hi, scan_points >= 3,
/// tol_hz > 0; throws ValidationError naming the bad argument.
double locateExtremum(const std::function<double(double)>& g, double f_lo_hz, double f_hi_hz, bool find_max,
                      int scan_points = 400, double tol_hz = 1e-4);

}  // namespace wheelset
