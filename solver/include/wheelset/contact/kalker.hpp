#pragma once
// Kalker's coefficient c11 of the linear theory of rolling contact (longitudinal creepage) for
// elliptical contact areas, from his table (Kalker 1967; reproduced as Table E.3 of Kalker,
// "Three-dimensional elastic bodies in rolling contact", 1990) for nu = 0, 0.25, 0.5 and
// g = min(a/b, b/a) = 0.1 .. 1.0, a the semi-axis in the rolling direction.
// Interpolation: linear in g between table rows, then quadratic (Lagrange through the three
// tabulated nu) in 1/c11, which varies more evenly with nu than c11 does. Outside the table
// (g < 0.1) the call is rejected: such slender ellipses are not wheel–rail contacts here.

namespace wheelset {

/// c11 for Poisson's ratio nu in [0, 0.5] and semi-axis ratio a/b in [0.1, 10].
double kalkerC11(double poisson_ratio, double a_over_b);

}  // namespace wheelset
