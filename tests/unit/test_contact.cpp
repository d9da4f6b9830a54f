// Hertz contact (MODEL.md §4): the circular limit, the load exponents, the linearised
// stiffness against a finite difference, and the wheel–rail reference contact.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wheelset/hertz_contact.hpp"
#include "wheelset/validation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

constexpr double kClosedFormRelTol = 1e-6;  // eccentricity found by bisection to 1e-15

Material steel() { return Material{}; }

TEST(HertzContact, EqualCurvaturesGiveTheSphereSolution) {
  const double r = 0.4, q = 5e4;
  const auto c = hertzContact(q, 0.5 / r, 0.5 / r, steel());
  const double e_star = steel().youngs_modulus_pa / (2 * (1 - 0.09));
  const double a = std::cbrt(3 * q * r / (4 * e_star));
  EXPECT_NEAR(c.semi_axis_x_m / a, 1.0, kClosedFormRelTol);
  EXPECT_NEAR(c.semi_axis_y_m / a, 1.0, kClosedFormRelTol);
  EXPECT_NEAR(c.approach_m / (a * a / r), 1.0, kClosedFormRelTol);
  EXPECT_NEAR(c.max_pressure_pa / (3 * q / (2 * pi * a * a)), 1.0, kClosedFormRelTol);
}

TEST(HertzContact, SemiAxesGrowAsTheCubeRootOfTheLoad) {
  const auto c1 = hertzContact(1e5, 0.8, 1.667, steel());
  const auto c8 = hertzContact(8e5, 0.8, 1.667, steel());
  EXPECT_NEAR(c8.semi_axis_x_m / c1.semi_axis_x_m, 2.0, kClosedFormRelTol);
  EXPECT_NEAR(c8.semi_axis_y_m / c1.semi_axis_y_m, 2.0, kClosedFormRelTol);
  EXPECT_NEAR(c8.approach_m / c1.approach_m, 4.0, kClosedFormRelTol);  // delta ~ Q^(2/3)
  EXPECT_NEAR(c8.hertz_constant / c1.hertz_constant, 1.0, kClosedFormRelTol);
}

TEST(HertzContact, StiffnessIsTheDerivativeOfTheLoadApproachCurve) {
  // Central difference of Q(delta) with a relative step 1e-4: truncation ~1e-8.
  constexpr double kFiniteDifferenceRelTol = 1e-6;
  const double q = 1e5, h = 1e-4 * q;
  const auto c = hertzContact(q, 0.8, 1.667, steel());
  const auto up = hertzContact(q + h, 0.8, 1.667, steel());
  const auto down = hertzContact(q - h, 0.8, 1.667, steel());
  const double fd = 2 * h / (up.approach_m - down.approach_m);
  EXPECT_NEAR(c.stiffness_n_m / fd, 1.0, kFiniteDifferenceRelTol);
  EXPECT_NEAR(c.stiffness_n_m / (1.5 * std::pow(c.hertz_constant, 2.0 / 3.0) * std::cbrt(q)), 1.0, 1e-12);
}

TEST(HertzContact, EllipseIsElongatedAlongTheSmallerCurvature) {
  // Johnson's approximation b/a ~ (A/B)^(2/3) holds within a few per cent for B/A < 5.
  constexpr double kApproximationRelTol = 0.03;
  const auto c = hertzContact(1e5, 0.8, 1.667, steel());
  EXPECT_GT(c.semi_axis_x_m, c.semi_axis_y_m);
  EXPECT_NEAR((c.semi_axis_y_m / c.semi_axis_x_m) / std::pow(0.8 / 1.667, 2.0 / 3.0), 1.0, kApproximationRelTol);
  const auto swapped = hertzContact(1e5, 1.667, 0.8, steel());
  EXPECT_NEAR(swapped.semi_axis_y_m, c.semi_axis_x_m, 1e-15);
  EXPECT_NEAR(swapped.stiffness_n_m, c.stiffness_n_m, 1e-3);
}

TEST(HertzContact, ReferenceWheelRailContact) {
  // New 1250 mm wheel, conical tread, UIC60 crown 0.30 m, 100 kN: a few mm semi-axes and a
  // contact stiffness of order 1.5 GN/m, as usual for locomotive wheels.
  const ContactParameters p;
  const auto c = wheelRailContact(p, 0.625, steel(), p.static_wheel_load_n);
  std::cout << "reference contact: a = " << c.semi_axis_x_m * 1e3 << " mm, b = " << c.semi_axis_y_m * 1e3
            << " mm, k_H = " << c.stiffness_n_m << " N/m, p0 = " << c.max_pressure_pa << " Pa\n";
  EXPECT_GT(c.stiffness_n_m, 1.0e9);
  EXPECT_LT(c.stiffness_n_m, 2.0e9);
  EXPECT_GT(c.max_pressure_pa, 0.8e9);
  EXPECT_LT(c.max_pressure_pa, 1.5e9);
}

TEST(HertzContact, RejectsBadInputNamingTheField) {
  EXPECT_THROW(hertzContact(-1.0, 0.8, 1.6, steel()), ValidationError);
  ContactParameters p;
  p.rail_crown_radius_m = 0.0;
  try {
    p.validate();
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "contact.rail_crown_radius");
  }
  p = ContactParameters{};
  p.wheel_transverse_radius_m = std::nan("");
  EXPECT_THROW(p.validate(), ValidationError);
}

}  // namespace
}  // namespace wheelset
