#pragma once
// n-point Gauss–Legendre rule on [0, 1] (exact for polynomials of degree 2n - 1).

#include <vector>

namespace wheelset {

struct QuadratureRule {
  std::vector<double> points;   // in [0, 1]
  std::vector<double> weights;  // sum to 1
};

/// Nodes by Newton iteration on the Legendre polynomial P_n; n >= 1.
QuadratureRule gaussLegendre(int n);

}  // namespace wheelset
