#include "wheelset/numerics/gauss_legendre.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

#include "wheelset/numerics/scalar_root.hpp"

namespace wheelset {

namespace {
// Newton step on a node in [-1, 1]: 1e-14 sits just above the round-off floor of the Legendre
// recurrence, so a converged node always reaches it (the old 1e-16 test could not be met).
constexpr double kNewtonTolerance = 1e-14;
}  // namespace

QuadratureRule gaussLegendre(int n) {
  assert(n >= 1);
  QuadratureRule q;
  q.points.resize(n);
  q.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    // Chebyshev-like initial guess of the i-th root of P_n on [-1, 1], then Newton.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    bool converged = false;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const double pn = (n == 1) ? x : p1;
      const double pnm1 = (n == 1) ? 1.0 : p0;
      dp = n * (x * pn - pnm1) / (x * x - 1.0);
      const double dx = pn / dp;
      x -= dx;
      if (std::abs(dx) <= kNewtonTolerance) {
        converged = true;
        break;
      }
    }
    if (!converged) throw ConvergenceError("Gauss-Legendre node " + std::to_string(i), kNewtonTolerance, 0.0, 100);
    q.points[i] = 0.5 * (1.0 - x);
    q.weights[i] = 1.0 / ((1.0 - x * x) * dp * dp);  // = (2/((1-x^2) P_n'^2)) / 2 on [0, 1]
  }
  return q;
}

}  // namespace wheelset
