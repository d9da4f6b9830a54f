#pragma once
// Hertz contact between wheel and rail (MODEL.md §4, §5): elliptical contact of two steel
// bodies with principal relative curvatures A (rolling direction x) and B (lateral y).
// Exact solution with complete elliptic integrals (Johnson, Contact Mechanics, §4.2):
//   B/A = [(a/b)^2 E(e) - K(e)] / [K(e) - E(e)] (a along the smaller curvature),
//   a^3 = 3 Q (K - E) / (2 pi E* e^2 A_small),  delta = p0 b K(e) / E*,  p0 = 3 Q / (2 pi a b),
// with E* = E / (2 (1 - nu^2)) for two bodies of the same material. Q = C_H delta^(3/2), so the
// linearised contact stiffness is k_H = dQ/d delta = (3/2) C_H^(2/3) Q^(1/3) = 1.5 Q / delta.

#include "wheelset/parameters/parameter_table.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset {

/// Wheel–rail contact geometry and static load.
struct ContactParameters {
  double static_wheel_load_n = 100e3;           // Q0 > 0
  double rail_crown_radius_m = 0.30;            // > 0, transverse radius of the rail head
  double wheel_transverse_radius_m = 1.0 / 0.0;  // > 0 or +inf (conical tread)

  void validate() const;
  static ContactParameters fromTable(const ParameterTable& t);
};

struct HertzContact {
  double semi_axis_x_m = 0;      // a: rolling direction
  double semi_axis_y_m = 0;      // b: lateral
  double approach_m = 0;         // delta: mutual approach of distant points
  double max_pressure_pa = 0;    // p0
  double hertz_constant = 0;     // C_H in Q = C_H delta^(3/2), N/m^(3/2)
  double stiffness_n_m = 0;      // k_H = dQ/d delta at the load
  double eccentricity = 0;       // e of the ellipse (0: circle)
};

/// Contact of two bodies of one material: curvature sums A (x), B (y) > 0 in 1/m, load > 0.
HertzContact hertzContact(double load_n, double curvature_x, double curvature_y, const Material& m);
/// Wheel (rolling radius R, transverse radius from p) on the rail head (crown radius), at `load_n`.
HertzContact wheelRailContact(const ContactParameters& p, double wheel_radius_m, const Material& m,
                              double load_n);

}  // namespace wheelset
