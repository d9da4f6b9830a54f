#include "wheelset/extremum.hpp"

#include <cmath>

#include "wheelset/frequency_grid.hpp"
#include "wheelset/validation.hpp"

namespace wheelset {

double locateExtremum(const std::function<double(double)>& value, double f_lo_hz, double f_hi_hz, bool find_max,
                      int scan_points, double tol_hz) {
  requirePositive("f_lo", f_lo_hz);
  requireLess("f_lo", f_lo_hz, "f_hi", f_hi_hz);
  requireFinite("f_hi", f_hi_hz);
  require(scan_points >= 3, "scan_points", scan_points, "scan_points >= 3");
  requirePositive("tol_hz", tol_hz);
  // Objective to minimise.
  auto g = [&](double f) { return find_max ? -value(f) : value(f); };
  const FrequencyGrid grid = FrequencyGrid::logarithmic(f_lo_hz, f_hi_hz, scan_points);
  std::size_t best = 0;
  double g_best = g(grid[0]);
  for (std::size_t i = 1; i < grid.size(); ++i) {
    const double v = g(grid[i]);
    if (v < g_best) g_best = v, best = i;
  }
  double a = grid[best == 0 ? 0 : best - 1];
  double b = grid[best + 1 == grid.size() ? best : best + 1];
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double g1 = g(x1), g2 = g(x2);
  while (b - a > tol_hz) {
    if (g1 < g2) {
      b = x2, x2 = x1, g2 = g1;
      x1 = b - r * (b - a), g1 = g(x1);
    } else {
      a = x1, x1 = x2, g1 = g2;
      x2 = a + r * (b - a), g2 = g(x2);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace wheelset
