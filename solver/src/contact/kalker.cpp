#include "wheelset/contact/kalker.hpp"

#include <array>
#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

// c11 for nu = 0, 0.25, 0.5; rows g = 0.1, 0.2, ..., 1.0.
constexpr std::array<std::array<double, 3>, 10> kAShorter = {{  // a/b = g <= 1
    {2.51, 3.31, 4.85}, {2.59, 3.37, 4.81}, {2.68, 3.44, 4.80}, {2.78, 3.53, 4.82}, {2.88, 3.62, 4.83},
    {2.98, 3.72, 4.91}, {3.09, 3.81, 4.97}, {3.19, 3.91, 5.05}, {3.29, 4.01, 5.12}, {3.40, 4.12, 5.20}}};
constexpr std::array<std::array<double, 3>, 10> kALonger = {{  // b/a = g < 1
    {10.7, 11.7, 12.9}, {6.96, 7.78, 8.82}, {5.57, 6.34, 7.34}, {4.84, 5.57, 6.57}, {4.37, 5.10, 6.11},
    {4.06, 4.78, 5.80}, {3.82, 4.54, 5.58}, {3.65, 4.36, 5.42}, {3.51, 4.22, 5.30}, {3.40, 4.12, 5.20}}};

}  // namespace

double kalkerC11(double nu, double a_over_b) {
  requireInClosedRange("poisson_ratio", nu, 0.0, 0.5);
  requireInClosedRange("contact.a_over_b", a_over_b, 0.1, 10.0);
  const bool a_shorter = a_over_b <= 1.0;
  const auto& table = a_shorter ? kAShorter : kALonger;
  const double g = a_shorter ? a_over_b : 1.0 / a_over_b;
  const double pos = std::min(9.0, std::max(0.0, 10.0 * g - 1.0));  // 0 at g = 0.1, 9 at g = 1
  const int row = std::min(8, static_cast<int>(pos));
  const double w = pos - row;
  std::array<double, 3> inv{};
  for (int k = 0; k < 3; ++k) inv[k] = 1.0 / ((1 - w) * table[row][k] + w * table[row + 1][k]);
  // Lagrange basis on nu = 0, 0.25, 0.5.
  const double l0 = (nu - 0.25) * (nu - 0.5) / ((0 - 0.25) * (0 - 0.5));
  const double l1 = (nu - 0.0) * (nu - 0.5) / ((0.25 - 0.0) * (0.25 - 0.5));
  const double l2 = (nu - 0.0) * (nu - 0.25) / ((0.5 - 0.0) * (0.5 - 0.25));
  return 1.0 / (l0 * inv[0] + l1 * inv[1] + l2 * inv[2]);
}

}  // namespace wheelset
