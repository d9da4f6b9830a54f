#include "wheelset/parameters/wheelset_parameters.hpp"

#include <cmath>
#include <numbers>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

void Material::validate() const {
  requirePositive("material.youngs_modulus", youngs_modulus_pa);
  requirePositive("material.shear_modulus", shear_modulus_pa);
  requirePositive("material.density", density_kg_m3);
  requireFinite("material.poisson_ratio", poisson_ratio);
  require(poisson_ratio >= 0.0 && poisson_ratio < 0.5, "material.poisson_ratio", poisson_ratio,
          "0 <= material.poisson_ratio < 0.5");
}

Material Material::fromTable(const ParameterTable& t) {
  Material m;
  m.youngs_modulus_pa = t.get("material.youngs_modulus", "Pa");
  m.shear_modulus_pa = t.get("material.shear_modulus", "Pa");
  m.density_kg_m3 = t.get("material.density", "kg/m^3");
  m.poisson_ratio = t.get("material.poisson_ratio", "1");
  m.validate();
  return m;
}

std::string_view toString(WearState w) {
  switch (w) {
    case WearState::kNew: return "new";
    case WearState::kHalfWorn: return "half-worn";
    case WearState::kWorn: return "worn";
  }
  return "?";
}

WearState parseWearState(std::string_view text, std::string_view field) {
  if (text == "new") return WearState::kNew;
  if (text == "half-worn") return WearState::kHalfWorn;
  if (text == "worn") return WearState::kWorn;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'",
                        std::string(field) + " is one of new, half-worn, worn");
}

void WheelGeometry::validate(const Material& m) const {
  requirePositive("wheel.ring_inner_radius", ring_inner_radius_m);
  requirePositive("wheel.radius_worn", radius_worn_m);
  requirePositive("wheel.radius_half_worn", radius_half_worn_m);
  requirePositive("wheel.radius_new", radius_new_m);
  requireLess("wheel.ring_inner_radius", ring_inner_radius_m, "wheel.radius_worn", radius_worn_m);
  requireLess("wheel.radius_worn", radius_worn_m, "wheel.radius_half_worn", radius_half_worn_m);
  requireLess("wheel.radius_half_worn", radius_half_worn_m, "wheel.radius_new", radius_new_m);
  requireNonNegative("wheel.core_axial_inertia", core_axial_inertia_kgm2);
  requirePositive("wheel.ring_width", ring_width_m);
  requirePositive("wheel.mass_new", mass_new_kg);
  const double ring = ringMass(radius_new_m, m);
  require(mass_new_kg > ring, "wheel.mass_new", mass_new_kg,
          "wheel.mass_new > ring mass at wheel.radius_new (= " + formatValue(ring) +
              " kg): the wheel centre has mass");
  requireNonNegative("wheel.diametral_inertia_ratio", diametral_inertia_ratio);
}

double WheelGeometry::radius(WearState w) const {
  switch (w) {
    case WearState::kNew: return radius_new_m;
    case WearState::kHalfWorn: return radius_half_worn_m;
    case WearState::kWorn: return radius_worn_m;
  }
  return radius_new_m;
}

double WheelGeometry::ringMass(double r, const Material& m) const {
  return m.density_kg_m3 * pi * ring_width_m * (r * r - ring_inner_radius_m * ring_inner_radius_m);
}

double WheelGeometry::axialInertia(double r, const Material& m) const {
  const double ri4 = std::pow(ring_inner_radius_m, 4);
  return core_axial_inertia_kgm2 + 0.5 * pi * m.density_kg_m3 * ring_width_m * (std::pow(r, 4) - ri4);
}

double WheelGeometry::mass(double r, const Material& m) const {
  const double core_mass = mass_new_kg - ringMass(radius_new_m, m);
  return core_mass + ringMass(r, m);
}

void WheelsetParameters::validate() const {
  material.validate();
  requirePositive("axle.length", axle_length_m);
  requireInOpenRange("axle.wheel_seat_from_end", wheel_seat_m, 0.0, 0.5 * axle_length_m);
  requireInOpenRange("axle.crown_position", crown_position_m, 0.0, axle_length_m);
  requirePositive("axle.mean_diameter", mean_diameter_m);
  requirePositive("axle.bending_diameter", bending_diameter_m);
  requireInOpenRange("axle.running_circle_spacing", running_circle_spacing_m, 0.0, axle_length_m);
  wheel.validate(material);
  requireNonNegative("crown.axial_inertia", crown_axial_inertia_kgm2);
  requireNonNegative("crown.mass", crown_mass_kg);
  requireNonNegative("crown.diametral_inertia_ratio", crown_diametral_inertia_ratio);
  requireNonNegative("axle_box.mass", axle_box_mass_kg);
  requireInOpenRange("axle_box.half_spacing", axle_box_half_spacing_m, 0.0, 0.5 * axle_length_m);
  requireFinite("wheelset.modal_damping_ratio", modal_damping_ratio);
  require(modal_damping_ratio >= 0.0 && modal_damping_ratio < 1.0, "wheelset.modal_damping_ratio",
          modal_damping_ratio, "0 <= wheelset.modal_damping_ratio < 1");
}

WheelsetParameters WheelsetParameters::fromTable(const ParameterTable& t) {
  WheelsetParameters p;
  p.material = Material::fromTable(t);
  p.axle_length_m = t.get("axle.length", "m");
  p.wheel_seat_m = t.get("axle.wheel_seat_from_end", "m");
  p.crown_position_m = t.get("axle.crown_position", "m");
  p.mean_diameter_m = t.get("axle.mean_diameter", "m");
  p.bending_diameter_m = t.get("axle.bending_diameter", "m");
  p.running_circle_spacing_m = t.get("axle.running_circle_spacing", "m");
  p.wheel.radius_new_m = t.get("wheel.radius_new", "m");
  p.wheel.radius_half_worn_m = t.get("wheel.radius_half_worn", "m");
  p.wheel.radius_worn_m = t.get("wheel.radius_worn", "m");
  p.wheel.core_axial_inertia_kgm2 = t.get("wheel.core_axial_inertia", "kg*m^2");
  p.wheel.ring_width_m = t.get("wheel.ring_width", "m");
  p.wheel.ring_inner_radius_m = t.get("wheel.ring_inner_radius", "m");
  p.wheel.mass_new_kg = t.get("wheel.mass_new", "kg");
  p.wheel.diametral_inertia_ratio = t.get("wheel.diametral_inertia_ratio", "1");
  p.crown_axial_inertia_kgm2 = t.get("crown.axial_inertia", "kg*m^2");
  p.crown_mass_kg = t.get("crown.mass", "kg");
  p.crown_diametral_inertia_ratio = t.get("crown.diametral_inertia_ratio", "1");
  p.axle_box_mass_kg = t.get("axle_box.mass", "kg");
  p.axle_box_half_spacing_m = t.get("axle_box.half_spacing", "m");
  p.modal_damping_ratio = t.get("wheelset.modal_damping_ratio", "1");
  p.validate();
  return p;
}

WheelsetParameters WheelsetParameters::reference() { return fromTable(ParameterTable::reference()); }

double WheelsetParameters::polarMoment() const { return pi * std::pow(mean_diameter_m, 4) / 32.0; }
double WheelsetParameters::bendingMoment() const { return pi * std::pow(bending_diameter_m, 4) / 64.0; }
double WheelsetParameters::axleMassPerLength() const {
  return material.density_kg_m3 * pi * mean_diameter_m * mean_diameter_m / 4.0;
}

}  // namespace wheelset
