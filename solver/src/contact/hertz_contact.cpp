#include "wheelset/contact/hertz_contact.hpp"

#include <cmath>
#include <numbers>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

using std::numbers::pi;

// (K(e) - E(e)) / e^2, with its series below e = 1e-4 where the difference cancels.
double kMinusEOverE2(double e) {
  if (e < 1e-4) return pi / 4 * (1 + 3.0 / 8.0 * e * e);
  return (std::comp_ellint_1(e) - std::comp_ellint_2(e)) / (e * e);
}

// Curvature ratio B/A (>= 1) produced by eccentricity e.
double curvatureRatio(double e) {
  if (e < 1e-4) return 1 + e * e * 3.0 / 4.0;  // limit of the Hertz relation
  const double k = std::comp_ellint_1(e), ee = std::comp_ellint_2(e);
  return (ee / (1 - e * e) - k) / (k - ee);
}

}  // namespace

void ContactParameters::validate() const {
  requirePositive("contact.static_wheel_load", static_wheel_load_n);
  requirePositive("contact.rail_crown_radius", rail_crown_radius_m);
  require(wheel_transverse_radius_m > 0 && !std::isnan(wheel_transverse_radius_m), "contact.wheel_transverse_radius",
          wheel_transverse_radius_m, "contact.wheel_transverse_radius > 0 (inf allowed: conical tread)");
}

ContactParameters ContactParameters::fromTable(const ParameterTable& t) {
  ContactParameters p;
  p.static_wheel_load_n = t.get("contact.static_wheel_load", "N");
  p.rail_crown_radius_m = t.get("contact.rail_crown_radius", "m");
  p.wheel_transverse_radius_m = t.get("contact.wheel_transverse_radius", "m", /*allow_inf=*/true);
  p.validate();
  return p;
}

HertzContact hertzContact(double load, double ax, double by, const Material& m) {
  requirePositive("contact.load", load);
  requirePositive("contact.curvature_x", ax);
  requirePositive("contact.curvature_y", by);
  m.validate();
  const double e_star = m.youngs_modulus_pa / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double small = std::min(ax, by), ratio = std::max(ax, by) / small;
  // curvatureRatio is increasing in e: bisection on [0, 1).
  double lo = 0.0, hi = 1.0 - 1e-15;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (curvatureRatio(mid) < ratio ? lo : hi) = mid;
  }
  const double e = 0.5 * (lo + hi);
  const double major = std::cbrt(3.0 * load * kMinusEOverE2(e) / (2.0 * pi * e_star * small));
  const double minor = major * std::sqrt(1.0 - e * e);
  HertzContact c;
  c.eccentricity = e;
  // The major axis lies along the direction of the smaller curvature.
  c.semi_axis_x_m = ax <= by ? major : minor;
  c.semi_axis_y_m = ax <= by ? minor : major;
  c.max_pressure_pa = 3.0 * load / (2.0 * pi * major * minor);
  c.approach_m = c.max_pressure_pa * minor * std::comp_ellint_1(e) / e_star;
  c.hertz_constant = load / std::pow(c.approach_m, 1.5);
  c.stiffness_n_m = 1.5 * load / c.approach_m;
  return c;
}

HertzContact wheelRailContact(const ContactParameters& p, double wheel_radius, const Material& m, double load) {
  p.validate();
  requirePositive("wheel_radius", wheel_radius);
  // Rolling direction: wheel radius (the rail is straight); lateral: wheel tread + rail crown.
  const double ax = 0.5 / wheel_radius;
  const double by = 0.5 * (1.0 / p.rail_crown_radius_m + 1.0 / p.wheel_transverse_radius_m);
  return hertzContact(load, ax, by, m);
}

}  // namespace wheelset
