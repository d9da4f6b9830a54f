// Hertz contact (MODEL.md §4): the circular limit, the load exponents, an independent solution
// (Hertz's potential integrals by quadrature) for the semi-axes, the approach and, by a finite
// difference of its load–approach law, the contact stiffness; the wheel–rail reference contact.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "wheelset/contact/hertz_contact.hpp"
#include "wheelset/numerics/validation.hpp"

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

// --- Independent route: Hertz's potential integrals by quadrature ---
// For p = p0 sqrt(1 - x^2/a^2 - y^2/b^2) the surface displacement is (L - M x^2 - N y^2)/(pi E*)
// (Johnson, Contact Mechanics, ch. 3-4), so the approach is delta = L/(pi E*) and the gap
// curvatures are A = M/(pi E*), B = N/(pi E*), with Q = (2/3) pi a b p0 and
//   L = (pi p0 a b/2) int_0^inf dw / sqrt((a^2+w)(b^2+w)w),
//   M, N: the same with an extra 1/(a^2+w), 1/(b^2+w).
// With w = b^2 tan^2(t) each becomes a smooth pi-periodic integral over t in [0, pi/2],
// integrated by the trapezoid rule (spectrally accurate). No elliptic-integral library call,
// no eccentricity relation: nothing here is shared with hertz_contact.cpp.
struct IndependentHertz {
  double a = 0, b = 0, approach = 0, max_pressure = 0;
};

// int_0^{pi/2} f(t) dt for a smooth even pi-periodic f: trapezoid, exact to round-off here.
template <class F>
double periodicQuadrature(F f) {
  // Poles at t = pi/2 +- i atanh(b/a): error ~ exp(-4 kNodes atanh(b/a)), below round-off
  // for b/a >= 0.05 (the bisection range).
  constexpr int kNodes = 400;
  const double h = 0.5 * pi / kNodes;
  double sum = 0.5 * (f(0.0) + f(0.5 * pi));
  for (int k = 1; k < kNodes; ++k) sum += f(k * h);
  return sum * h;
}

// The three integrals for a = 1, b = k (k <= 1), without the common factor pi p0 a b / 2.
struct HertzIntegrals {
  double l, m, n;
};
HertzIntegrals hertzIntegrals(double k) {
  auto d = [k](double t) { return std::cos(t) * std::cos(t) + k * k * std::sin(t) * std::sin(t); };
  return {2 * periodicQuadrature([&](double t) { return 1 / std::sqrt(d(t)); }),
          2 * periodicQuadrature([&](double t) { return std::cos(t) * std::cos(t) / std::pow(d(t), 1.5); }),
          2 / (k * k) * periodicQuadrature([&](double t) { return std::cos(t) * std::cos(t) / std::sqrt(d(t)); })};
}

// Contact of curvatures A <= B: a along A (the larger semi-axis).
IndependentHertz independentHertz(double q, double curvature_a, double curvature_b, const Material& mat) {
  const double e_star = mat.youngs_modulus_pa / (2 * (1 - mat.poisson_ratio * mat.poisson_ratio));
  // N/M = B/A fixes the shape k = b/a (N/M falls from large values to 1 as k goes to 1).
  double lo = 0.05, hi = 1.0;
  while (hi - lo > 1e-15) {
    const double mid = 0.5 * (lo + hi);
    const auto i = hertzIntegrals(mid);
    (i.n / i.m > curvature_b / curvature_a ? lo : hi) = mid;
  }
  const double k = 0.5 * (lo + hi);
  const auto i = hertzIntegrals(k);
  // pi p0 a b / 2 = 3Q/4; M scales as a^-3: A = 3 Q i.m / (4 pi E* a^3).
  IndependentHertz h;
  h.a = std::cbrt(3 * q * i.m / (4 * pi * e_star * curvature_a));
  h.b = k * h.a;
  h.approach = 3 * q * i.l / (4 * pi * e_star * h.a);  // L scales as 1/a
  h.max_pressure = 3 * q / (2 * pi * h.a * h.b);
  return h;
}

TEST(HertzContact, AgreesWithTheIndependentQuadratureSolution) {
  // Both routes are exact; the quadrature and the bisections are converged to round-off.
  // (Curvature ratios B/A - 1 below ~1e-6 are left out: there hertz_contact.cpp's exact
  // K - E cancels to ~1e-16 / e^2 above its series switch at e = 1e-4, and the semi-axes of a
  // near-circle come out ~1e-8 off; the circle itself is checked above.)
  constexpr double kIndependentRelTol = 1e-9;
  for (double ratio : {1.001, 1.2, 1.667 / 0.8, 3.0, 8.0}) {
    const double ax = 0.8, by = 0.8 * ratio, q = 1e5;
    const auto c = hertzContact(q, ax, by, steel());
    const auto h = independentHertz(q, ax, by, steel());
    EXPECT_NEAR(c.semi_axis_x_m / h.a, 1.0, kIndependentRelTol) << ratio;
    EXPECT_NEAR(c.semi_axis_y_m / h.b, 1.0, kIndependentRelTol) << ratio;
    EXPECT_NEAR(c.approach_m / h.approach, 1.0, kIndependentRelTol) << ratio;
    EXPECT_NEAR(c.max_pressure_pa / h.max_pressure, 1.0, kIndependentRelTol) << ratio;
  }
}

TEST(HertzContact, StiffnessIsTheDerivativeOfTheIndependentLoadApproachLaw) {
  // k_H = dQ/d delta by a central difference of the independent delta(Q) (quadrature route),
  // relative step 1e-4: truncation (h/Q)^2 |(2/3)(-1/3)(-4/3)|/6 ~ 5e-10, round-off
  // ~1e-16/1e-4 = 1e-12.
  constexpr double kFiniteDifferenceRelTol = 1e-8;
  for (double q : {2e4, 1e5, 3e5}) {
    const double h = 1e-4 * q;
    const auto c = hertzContact(q, 0.8, 1.667, steel());
    const double fd =
        2 * h / (independentHertz(q + h, 0.8, 1.667, steel()).approach - independentHertz(q - h, 0.8, 1.667, steel()).approach);
    EXPECT_NEAR(c.stiffness_n_m / fd, 1.0, kFiniteDifferenceRelTol) << q;
  }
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
  // New 1250 mm wheel, conical tread, UIC60 crown 0.30 m, 100 kN. The README quotes a = 8.3 mm,
  // b = 5.1 mm, k_H = 1.52 GN/m: pinned to half a unit of the last quoted digit. The values
  // themselves come from the independent quadrature route (the physics check).
  constexpr double kQuotedSemiAxisTol_mm = 0.05;   // "8.3 mm", "5.1 mm"
  constexpr double kQuotedStiffnessTol_gn_m = 0.005;  // "1.52 GN/m"
  constexpr double kIndependentRelTol = 1e-9;      // as in AgreesWithTheIndependentQuadratureSolution
  // Finite difference of the independent delta(Q), see StiffnessIsTheDerivative...
  constexpr double kFiniteDifferenceRelTol = 1e-8;
  const ContactParameters p;
  const double q = p.static_wheel_load_n, r = 0.625;
  const auto c = wheelRailContact(p, r, steel(), q);
  std::cout << "reference contact: a = " << c.semi_axis_x_m * 1e3 << " mm, b = " << c.semi_axis_y_m * 1e3
            << " mm, k_H = " << c.stiffness_n_m << " N/m, p0 = " << c.max_pressure_pa << " Pa\n";
  const double ax = 0.5 / r, by = 0.5 / p.rail_crown_radius_m;  // conical tread: no wheel curvature
  const auto h = independentHertz(q, ax, by, steel());
  EXPECT_NEAR(c.semi_axis_x_m / h.a, 1.0, kIndependentRelTol);
  EXPECT_NEAR(c.semi_axis_y_m / h.b, 1.0, kIndependentRelTol);
  EXPECT_NEAR(c.max_pressure_pa / h.max_pressure, 1.0, kIndependentRelTol);
  const double dq = 1e-4 * q;
  const double k_fd = 2 * dq / (independentHertz(q + dq, ax, by, steel()).approach -
                                independentHertz(q - dq, ax, by, steel()).approach);
  EXPECT_NEAR(c.stiffness_n_m / k_fd, 1.0, kFiniteDifferenceRelTol);
  EXPECT_NEAR(h.a * 1e3, 8.3, kQuotedSemiAxisTol_mm);
  EXPECT_NEAR(h.b * 1e3, 5.1, kQuotedSemiAxisTol_mm);
  EXPECT_NEAR(k_fd * 1e-9, 1.52, kQuotedStiffnessTol_gn_m);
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
