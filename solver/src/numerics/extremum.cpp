#include "wheelset/numerics/extremum.hpp"

#include <cmath>
#include <limits>

#include "wheelset/numerics/frequency_grid.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

double locateExtremum(const std::function<double(double)>& value, double lo, double hi, bool find_max,
                      int scan_points, double tolerance) {
  requirePositive("lo", lo);
  requireLess("lo", lo, "hi", hi);
  requireFinite("hi", hi);
  require(scan_points >= 3, "scan_points", scan_points, "scan_points >= 3");
  requirePositive("tolerance", tolerance);
  // Objective to minimise.
  auto g = [&](double f) { return find_max ? -value(f) : value(f); };
  const FrequencyGrid grid = FrequencyGrid::logarithmic(lo, hi, scan_points);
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
  // Golden section shrinks the bracket by r per step: the steps needed are known in advance,
  // and a tolerance below the round-off of the abscissa could never be met.
  require(tolerance >= 4 * std::numeric_limits<double>::epsilon() * hi, "tolerance", tolerance,
          "tolerance >= 4 ulp of the upper end (reachable in floating point)");
  const int max_steps = 10 + static_cast<int>(std::ceil(std::log(tolerance / (b - a)) / std::log(r)));
  for (int step = 0; b - a > tolerance; ++step) {
    if (step > max_steps) throw ConvergenceError("golden-section extremum", tolerance, b - a, step);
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
