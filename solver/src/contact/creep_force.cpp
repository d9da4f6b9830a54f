#include "wheelset/contact/creep_force.hpp"

#include <cmath>

#include "wheelset/numerics/dual.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

std::string_view toString(RailCondition c) { return c == RailCondition::kDry ? "dry" : "wet"; }

RailCondition parseRailCondition(std::string_view text, std::string_view field) {
  if (text == "dry") return RailCondition::kDry;
  if (text == "wet") return RailCondition::kWet;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'", std::string(field) + " is dry or wet");
}

void PolachParameters::validate() const {
  requireInOpenRange("creep.initial_slope_reduction", initial_slope_reduction, 0.0, 1.0 + 1e-12);
  requireInOpenRange("creep.slip_slope_reduction", slip_slope_reduction, 0.0, initial_slope_reduction + 1e-12);
  requireInOpenRange("creep.max_friction", max_friction, 0.0, 1.0 + 1e-12);
  requireInOpenRange("creep.friction_limit_ratio", friction_limit_ratio, 0.0, 1.0 + 1e-12);
  requireNonNegative("creep.friction_decay", friction_decay_s_m);
}

PolachParameters PolachParameters::fromTable(const ParameterTable& t, RailCondition c) {
  const std::string k = std::string("creep.") + std::string(toString(c)) + ".";
  PolachParameters p;
  p.initial_slope_reduction = t.get(k + "initial_slope_reduction", "1");
  p.slip_slope_reduction = t.get(k + "slip_slope_reduction", "1");
  p.max_friction = t.get(k + "max_friction", "1");
  p.friction_limit_ratio = t.get(k + "friction_limit_ratio", "1");
  p.friction_decay_s_m = t.get(k + "friction_decay", "s/m");
  p.validate();
  return p;
}

PolachParameters PolachParameters::withStaticFriction(double mu_s) const {
  requireInOpenRange("mu_s", mu_s, 0.0, 1.0 + 1e-12);
  PolachParameters p = *this;
  p.max_friction = mu_s;
  return p;
}

CreepContact CreepContact::fromHertz(const HertzContact& h, const Material& m, double reference_load_n) {
  CreepContact c;
  c.shear_modulus_pa = m.shear_modulus_pa;
  c.reference_load_n = reference_load_n;
  c.semi_axis_x_m = h.semi_axis_x_m;
  c.semi_axis_y_m = h.semi_axis_y_m;
  c.c11 = kalkerC11(m.poisson_ratio, h.semi_axis_x_m / h.semi_axis_y_m);
  return c;
}

PolachCreepModel::PolachCreepModel(const PolachParameters& p, const CreepContact& c) : p_(p), c_(c) {
  p_.validate();
  requirePositive("creep.shear_modulus", c_.shear_modulus_pa);
  requirePositive("creep.reference_load", c_.reference_load_n);
  requirePositive("creep.semi_axis_x", c_.semi_axis_x_m);
  requirePositive("creep.semi_axis_y", c_.semi_axis_y_m);
  requirePositive("creep.c11", c_.c11);
}

PolachCreepModel::LoadTerms PolachCreepModel::loadTerms(double load_n) const {
  LoadTerms q;
  q.load_n = load_n;
  if (load_n <= 0.0) return q;  // no contact: force() returns 0 (a NaN load goes on and stays NaN)
  const double ab = c_.semi_axis_x_m * c_.semi_axis_y_m * std::pow(load_n / c_.reference_load_n, 2.0 / 3.0);
  q.force_per_friction_n = 2.0 * load_n / M_PI;
  q.eps_per_creepage_mu = (M_PI * c_.shear_modulus_pa * c_.c11) * ab / (4.0 * load_n);
  return q;
}

double PolachCreepModel::kalkerSlope(double load_n) const {
  const double r = load_n / c_.reference_load_n;
  return c_.shear_modulus_pa * c_.semi_axis_x_m * c_.semi_axis_y_m * std::cbrt(r * r) * c_.c11;
}

PolachCreepModel::AdhesionLimit PolachCreepModel::adhesionLimit(double speed, double load, double s_max) const {
  requirePositive("speed", speed);
  requirePositive("load", load);
  requirePositive("s_max", s_max);
  // The maximum is located as the root of the exact slope dF/ds (dual numbers), not by
  // comparing values of F: F is flat at its maximum, so values locate it only to ~sqrt(eps)
  // relative, while the slope crosses zero linearly and locates it to round-off.
  using D1 = Dual<1>;
  auto slope = [&](double s) { return force(D1::variable(s, 0), speed, D1(load)).d[0]; };
  constexpr int kScanPoints = 400;              // logarithmic scan of [1e-5 s_max, s_max]
  constexpr double kScanStart = 1e-5;           // far below any traction creepage
  constexpr double kCreepageTolerance = 4e-16;  // relative: a few ulp of the creepage
  const double ratio = std::pow(1.0 / kScanStart, 1.0 / (kScanPoints - 1));
  double a = kScanStart * s_max, slope_a = slope(a);
  AdhesionLimit out;
  for (int k = 1; k < kScanPoints; ++k) {
    const double b = k == kScanPoints - 1 ? s_max : a * ratio;
    const double slope_b = slope(b);
    if (slope_a > 0 && slope_b <= 0) {
      out.found = true;
      out.creepage = bracketedRoot(slope, a, b, kCreepageTolerance * b, "adhesion-limit creepage (dF/ds = 0)");
      out.force_n = force(out.creepage, speed, load);
      return out;
    }
    a = b, slope_a = slope_b;
  }
  // F still rises at s_max: no maximum in range (the end values are reported).
  out.creepage = s_max;
  out.force_n = force(s_max, speed, load);
  return out;
}

PolachCreepModel::AdhesionLimit PolachCreepModel::requireAdhesionLimit(double speed, double load) const {
  const AdhesionLimit a = adhesionLimit(speed, load);
  require(a.found, "speed", speed,
          "the creep force has a maximum below creepage " + formatValue(kMaxCreepage) +
              " at this speed (at low speed the friction hardly falls with slip velocity)");
  return a;
}

}  // namespace wheelset
