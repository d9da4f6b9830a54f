#pragma once
// Parameters of the driving wheelset (MODEL.md §1–2, reference values in lema_reference.csv).
// Plain values, SI units; validate() checks every field and the model constructors call it.

#include <string>
#include <string_view>

#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

/// Isotropic linear-elastic material.
struct Material {
  double youngs_modulus_pa = 210e9;  // E > 0
  double shear_modulus_pa = 81e9;    // G > 0
  double density_kg_m3 = 7850.0;     // rho > 0
  double poisson_ratio = 0.30;       // 0 <= nu < 0.5

  void validate() const;
  static Material fromTable(const ParameterTable& t);
};

/// Wheel profile wear state; selects the wheel radius (1250 / 1210 / 1170 mm for LEMA).
enum class WearState { kNew, kHalfWorn, kWorn };
std::string_view toString(WearState w);
/// Parses "new", "half-worn", "worn"; throws ValidationError naming `field`.
WearState parseWearState(std::string_view text, std::string_view field = "wear");

/// Wheel as a tyre/rim ring (radii R_i..R, width w_t) on a centre (web + hub) whose inertia
/// and mass do not change with wear. J_xr(R) = J_core + (pi rho w_t / 2)(R^4 - R_i^4).
struct WheelGeometry {
  double radius_new_m = 0.625;        // R_new > R_half_worn
  double radius_half_worn_m = 0.605;  // R_half_worn > R_worn
  double radius_worn_m = 0.585;       // R_worn > R_i
  double core_axial_inertia_kgm2 = 45.9;  // >= 0, axial inertia of web + hub
  double ring_width_m = 0.161;            // > 0, axial width of the ring
  double ring_inner_radius_m = 0.54;      // > 0
  double mass_new_kg = 640.0;             // > ring mass at R_new (the centre has mass)
  double diametral_inertia_ratio = 0.5;   // >= 0, J_ry / J_xr (thin disc: 1/2)

  void validate(const Material& m) const;
  double radius(WearState w) const;
  double ringMass(double radius_m, const Material& m) const;                 // kg
  double axialInertia(double radius_m, const Material& m) const;             // kg m^2
  double mass(double radius_m, const Material& m) const;                     // kg
};

/// Geometry and rigid bodies of the driving wheelset. Positions x are measured along the axle
/// from the end next to wheel 1 (the wheel next to the gear crown): wheel 1 at x = a, wheel 2
/// at x = l - a, crown at x = b, axle boxes at l/2 -+ axle_box_half_spacing.
struct WheelsetParameters {
  Material material;
  double axle_length_m = 2.784;                // l > 0
  double wheel_seat_m = 0.642;                 // a: 0 < a < l/2
  double crown_position_m = 0.708;             // b: 0 < b < l (design variable)
  double mean_diameter_m = 0.2152;             // d > 0, torsion section and axle mass
  double bending_diameter_m = 0.2152;          // > 0, effective section for EI_y only
  double running_circle_spacing_m = 1.5;       // 2e: 0 < 2e < l
  WheelGeometry wheel;
  WearState wear = WearState::kNew;
  double crown_axial_inertia_kgm2 = 31.5;      // J_xc >= 0
  double crown_mass_kg = 350.0;                // M_c >= 0
  double crown_diametral_inertia_ratio = 0.5;  // J_cy / J_xc >= 0
  double axle_box_mass_kg = 250.0;             // M_ab >= 0, each
  double axle_box_half_spacing_m = 1.0;        // 0 < . < l/2
  double modal_damping_ratio = 0.01;           // zeta_t: 0 <= zeta < 1

  void validate() const;
  static WheelsetParameters fromTable(const ParameterTable& t);
  static WheelsetParameters reference();

  // Derived quantities (SI).
  double wheelRadius() const { return wheel.radius(wear); }
  double wheelAxialInertia() const { return wheel.axialInertia(wheelRadius(), material); }
  double wheelDiametralInertia() const { return wheel.diametral_inertia_ratio * wheelAxialInertia(); }
  double wheelMass() const { return wheel.mass(wheelRadius(), material); }
  double crownDiametralInertia() const { return crown_diametral_inertia_ratio * crown_axial_inertia_kgm2; }
  double polarMoment() const;         // Ip of the torsion section, m^4
  double bendingMoment() const;       // I_y of the bending section, m^4
  double axleMassPerLength() const;   // rho * pi d^2 / 4, kg/m
  double wheel1Position() const { return wheel_seat_m; }
  double wheel2Position() const { return axle_length_m - wheel_seat_m; }
};

}  // namespace wheelset
