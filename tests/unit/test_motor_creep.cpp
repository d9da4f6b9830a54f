// Motor characteristic and creep forces (MODEL.md §5): Kloss calibration and the equivalent
// circuit, Polach's creep curve (initial slope, saturation, the (k_A eps)^2 term, oddness),
// Kalker's c11 and the load scaling of the contact.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wheelset/contact/creep_force.hpp"
#include "wheelset/contact/kalker.hpp"
#include "wheelset/drive/motor.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

constexpr double kRoundOffRelTol = 1e-12;  // closed-form identities evaluated in double

MotorParameters motorParameters() { return MotorParameters::fromTable(ParameterTable::reference()); }

TEST(KlossMotor, ReproducesTheNominalAndBreakdownPoints) {
  const MotorParameters p = motorParameters();
  const KlossMotor m(p);
  // Nominal point: ideal rolling at V_n, new wheels.
  const double nominal_rotor = p.gear_ratio * p.nominal_speed_m_s / p.reference_wheel_radius_m;
  EXPECT_NEAR(m.torque(nominal_rotor) * p.gear_ratio / p.nominal_wheelset_torque_nm, 1.0, kRoundOffRelTol);
  // Breakdown: the maximum, C_k = 2.5 C_n, at slip s_k, with zero slope there.
  const double at_sk = m.synchronousSpeed() * (1 - m.breakdownSlip());
  EXPECT_NEAR(m.torque(at_sk) * p.gear_ratio / p.nominal_wheelset_torque_nm, p.breakdown_torque_ratio, kRoundOffRelTol);
  const double h = 1e-6 * at_sk;
  const double slope = (m.torque(at_sk + h) - m.torque(at_sk - h)) / (2 * h);
  EXPECT_LT(std::abs(slope) * at_sk / m.breakdownTorque(), 1e-6);  // relative slope ~ 0 (FD error 1e-12)
  // The nominal point lies on the stable branch (s_n < s_k), no torque at synchronism,
  // generating above it.
  EXPECT_LT(p.nominal_slip, m.breakdownSlip());
  EXPECT_EQ(m.torque(m.synchronousSpeed()), 0.0);
  EXPECT_LT(m.torque(1.01 * m.synchronousSpeed()), 0.0);
}

TEST(EquivalentCircuitMotor, WithoutStatorResistanceItIsKloss) {
  const KlossMotor kloss(motorParameters());
  const auto circuit = EquivalentCircuitMotor::matchingKloss(kloss, 2, 1500.0);
  for (double slip : {-0.05, -0.01, 0.001, 0.012, 0.0575, 0.3, 1.0}) {
    const double w = kloss.synchronousSpeed() * (1 - slip);
    EXPECT_NEAR(circuit.torque(w), kloss.torque(w), kRoundOffRelTol * kloss.breakdownTorque()) << "slip " << slip;
  }
}

TEST(EquivalentCircuitMotor, StatorResistanceMakesMotoringBreakdownLowerThanGenerating) {
  auto c = EquivalentCircuitMotor::matchingKloss(KlossMotor(motorParameters()), 2, 1500.0);
  c.stator_resistance_ohm = 0.2 * c.leakage_reactance_ohm;
  double motoring = 0, generating = 0;
  for (double slip = -0.5; slip <= 0.5; slip += 1e-4) {
    const double t = c.torque(c.synchronousSpeed() * (1 - slip));
    motoring = std::max(motoring, t);
    generating = std::max(generating, -t);
  }
  EXPECT_LT(motoring, generating);
}

PolachCreepModel referenceCreep(RailCondition cond, PolachParameters* override = nullptr) {
  const ParameterTable& t = ParameterTable::reference();
  const ContactParameters cp = ContactParameters::fromTable(t);
  const Material steel = Material::fromTable(t);
  const HertzContact h = wheelRailContact(cp, 0.625, steel, cp.static_wheel_load_n);
  return PolachCreepModel(override ? *override : PolachParameters::fromTable(t, cond),
                          CreepContact::fromHertz(h, steel, cp.static_wheel_load_n));
}

TEST(PolachCreepModel, InitialSlopeIsTheLinearKalkerValueScaledByTheReductionFactors) {
  // Central difference at s = +-1e-9: truncation ~1e-10 relative.
  constexpr double kSlopeRelTol = 1e-7;
  for (RailCondition c : {RailCondition::kDry, RailCondition::kWet}) {
    PolachParameters p = PolachParameters::fromTable(ParameterTable::reference(), c);
    p.friction_decay_s_m = 0.0;  // |s| V in mu has a kink at s = 0; the slope is taken without it
    const auto m = referenceCreep(c, &p);
    const double s = 1e-9, v = 20.0, q = 1e5;
    const double slope = (m.force(s, v, q) - m.force(-s, v, q)) / (2 * s);
    const double kalker = m.kalkerSlope(q) * 0.5 * (p.initial_slope_reduction + p.slip_slope_reduction);
    EXPECT_NEAR(slope / kalker, 1.0, kSlopeRelTol) << toString(c);
  }
  // Without reduction (k_A = k_S = 1) it is Kalker's linear theory.
  PolachParameters full = PolachParameters::fromTable(ParameterTable::reference(), RailCondition::kDry);
  full.initial_slope_reduction = full.slip_slope_reduction = 1.0;
  full.friction_decay_s_m = 0.0;
  const auto m = referenceCreep(RailCondition::kDry, &full);
  EXPECT_NEAR((m.force(1e-9, 20.0, 1e5) - m.force(-1e-9, 20.0, 1e5)) / 2e-9 / m.kalkerSlope(1e5), 1.0, kSlopeRelTol);
}

TEST(PolachCreepModel, SaturatesAtTheFrictionLimitAndIsOdd) {
  constexpr double kSaturationRelTol = 1e-3;  // arctan(k_S eps) = pi/2 - 1/(k_S eps), eps ~ 2e3
  PolachParameters p = PolachParameters::fromTable(ParameterTable::reference(), RailCondition::kDry);
  p.friction_decay_s_m = 0.0;  // constant mu
  const auto m = referenceCreep(RailCondition::kDry, &p);
  EXPECT_NEAR(m.force(10.0, 20.0, 1e5) / (1e5 * p.max_friction), 1.0, kSaturationRelTol);
  for (double s : {1e-4, 3e-3, 0.05}) EXPECT_DOUBLE_EQ(m.force(-s, 20.0, 1e5), -m.force(s, 20.0, 1e5));
}

TEST(PolachCreepModel, AdhesionTermPeaksWhereKAEpsIsOne) {
  // With k_S -> 0 and constant mu, F = (2 Q mu / pi) k_A eps / (1 + (k_A eps)^2) peaks at
  // k_A eps = 1 with F = Q mu / pi. (A code with k_A eps^2 would peak at eps = 1/sqrt(k_A).)
  constexpr double kPeakRelTol = 1e-6;  // golden-section location, flat maximum
  PolachParameters p = PolachParameters::fromTable(ParameterTable::reference(), RailCondition::kWet);
  p.slip_slope_reduction = 1e-9;
  p.friction_decay_s_m = 0.0;
  const auto m = referenceCreep(RailCondition::kWet, &p);
  const double q = 1e5;
  const auto peak = m.adhesionLimit(20.0, q, 0.5);
  const double eps_per_creepage = std::numbers::pi * m.kalkerSlope(q) / (4 * q * p.max_friction);
  EXPECT_NEAR(p.initial_slope_reduction * eps_per_creepage * peak.creepage, 1.0, kPeakRelTol);
  EXPECT_NEAR(peak.force_n / (q * p.max_friction / std::numbers::pi), 1.0, kPeakRelTol);
}

TEST(PolachCreepModel, ContactGrowsWithTheLoad) {
  // a b ~ Q^(2/3): eight times the load, four times the Kalker slope.
  const auto m = referenceCreep(RailCondition::kDry);
  EXPECT_NEAR(m.kalkerSlope(8e5) / m.kalkerSlope(1e5), 4.0, kRoundOffRelTol * 4);
  // Higher load, larger creep force at the same creepage; friction falls with slip velocity.
  EXPECT_GT(m.force(0.005, 20.0, 1.2e5), m.force(0.005, 20.0, 1e5));
  EXPECT_LT(m.friction(2.0), m.friction(0.1));
}

TEST(Kalker, TableNodesInterpolationAndLimits) {
  constexpr double kTableRelTol = 1e-12;  // at a node the interpolation returns the entry
  EXPECT_NEAR(kalkerC11(0.25, 0.5), 3.62, kTableRelTol * 3.62);
  EXPECT_NEAR(kalkerC11(0.0, 1.0 / 0.3), 5.57, kTableRelTol * 5.57);
  EXPECT_NEAR(kalkerC11(0.5, 1.0), 5.20, kTableRelTol * 5.20);
  // a/b = 1 is the same circle in both halves of the table.
  EXPECT_NEAR(kalkerC11(0.3, 1.0 - 1e-12), kalkerC11(0.3, 1.0 + 1e-12), 1e-9);
  // c11 grows with nu and with a/b (a longer ellipse in the rolling direction).
  EXPECT_LT(kalkerC11(0.25, 1.6), kalkerC11(0.3, 1.6));
  EXPECT_LT(kalkerC11(0.3, 1.6), kalkerC11(0.5, 1.6));
  EXPECT_LT(kalkerC11(0.3, 1.2), kalkerC11(0.3, 1.6));
  // nu = 0.3 lies between the 0.25 and 0.5 entries.
  const double c = kalkerC11(0.3, 0.5);
  EXPECT_GT(c, 3.62);
  EXPECT_LT(c, 4.83);
  EXPECT_THROW(kalkerC11(0.3, 0.05), ValidationError);
  EXPECT_THROW(kalkerC11(0.6, 1.0), ValidationError);
}

TEST(Kalker, ReferenceContactC11QuotedInTheReadme) {
  // README: c11 = 4.92 for the reference a/b = 1.63 (nu = 0.3). Pinned to half a unit of the
  // last quoted digit; the physics: it lies between the tabulated nu = 0.25 and 0.5 values at
  // that a/b (c11 grows with nu), and the creep model uses the Hertz semi-axes of the contact.
  constexpr double kQuotedTol = 0.005;  // two decimals quoted
  const auto m = referenceCreep(RailCondition::kDry);
  const CreepContact& c = m.contact();
  const double a_over_b = c.semi_axis_x_m / c.semi_axis_y_m;
  EXPECT_NEAR(a_over_b, 1.63, kQuotedTol);
  EXPECT_NEAR(c.c11, 4.92, kQuotedTol);
  EXPECT_NEAR(c.c11, kalkerC11(0.3, a_over_b), 1e-12);
  EXPECT_GT(c.c11, kalkerC11(0.25, a_over_b));
  EXPECT_LT(c.c11, kalkerC11(0.5, a_over_b));
}

TEST(DriveInputs, BadParametersAreRejectedNamingTheField) {
  PolachParameters p;
  p.slip_slope_reduction = 2.0;
  try {
    p.validate();
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "creep.slip_slope_reduction");
  }
  MotorParameters mp = motorParameters();
  mp.breakdown_torque_ratio = 0.9;
  try {
    KlossMotor m(mp);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "motor.breakdown_torque_ratio");
  }
  EXPECT_THROW(p.withStaticFriction(std::nan("")), ValidationError);
  EXPECT_THROW(parseRailCondition("icy", "--condition"), ValidationError);
}

}  // namespace
}  // namespace wheelset
