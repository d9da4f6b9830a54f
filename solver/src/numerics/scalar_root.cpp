#include "wheelset/numerics/scalar_root.hpp"

#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

ConvergenceError::ConvergenceError(std::string what_iterated, double tolerance, double reached, int iterations)
    : NumericalError("no convergence of " + what_iterated,
                     "(tolerance " + formatValue(tolerance) + " not reached after " + std::to_string(iterations) +
                         " iterations; reached " + formatValue(reached) + ")",
                     tolerance, iterations),
      what_(std::move(what_iterated)) {}

ConvergenceError::ConvergenceError(std::string what_iterated)
    : NumericalError("no convergence of " + what_iterated, "", std::nullopt, std::nullopt), what_(std::move(what_iterated)) {}

double bracketedRoot(const std::function<double(double)>& g, double lo, double hi, double x_tol, std::string_view what,
                     int max_iterations) {
  requireFinite("root.lo", lo);
  requireLess("root.lo", lo, "root.hi", hi);
  requirePositive("root.x_tolerance", x_tol);
  double a = lo, b = hi, ga = g(a), gb = g(b);
  requireFiniteResult(what, ga, "at the lower end of the bracket");
  requireFiniteResult(what, gb, "at the upper end of the bracket");
  if (ga == 0) return a;
  if (gb == 0) return b;
  if ((ga > 0) == (gb > 0))
    throw NumericalError(std::string(what), "has no root bracketed in [" + formatValue(lo) + ", " + formatValue(hi) +
                                                "]: no sign change (" + formatValue(ga) + " and " + formatValue(gb) +
                                                " at the ends)");
  int side = 0;  // which end was kept twice in a row (Illinois halving)
  for (int it = 0; it < max_iterations; ++it) {
    if (b - a <= x_tol) return 0.5 * (a + b);
    double c = (a * gb - b * ga) / (gb - ga);
    // Regula falsi can land on an end in round-off: bisect instead.
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double gc = g(c);
    requireFiniteResult(what, gc, "inside the bracket");
    if (gc == 0) return c;
    if ((gc > 0) == (gb > 0)) {
      b = c, gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c, ga = gc;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  if (b - a <= x_tol) return 0.5 * (a + b);
  throw ConvergenceError(std::string(what), x_tol, b - a, max_iterations);
}

}  // namespace wheelset
