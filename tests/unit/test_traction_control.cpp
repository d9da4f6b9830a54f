// Traction control of the converter-fed drive (MODEL.md §5b, traction_control.hpp): at a fixed
// speed and supply the controlled regime is the fixed-supply model's stationary regime (§5); the
// traction characteristic's constant-torque and constant-power ranges; a demand beyond the
// adhesion limit is outside the domain, naming the speed; bad parameters name their field.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "converter_case.hpp"
#include "rejected_field.hpp"
#include "wheelset/drive/traction_control.hpp"

namespace wheelset {
namespace {

using CaseDrive = ConverterCase;

AnalysisCase referenceCase(double r1_over_x = 0.0) {
  AnalysisCase c = dryConverterCase();
  if (r1_over_x > 0) {
    c.motor = MotorModel::kCircuit;
    c.stator_resistance_ratio = r1_over_x;
  }
  return c;
}

StationaryRegime ascendingOf(const std::vector<StationaryRegime>& rs) {
  for (const auto& r : rs)
    if (r.ascending) return r;
  throw std::runtime_error("no ascending regime");
}

// Newton on the creep balance to ~1e-14 and the controller's fixed point to 1e-12 Hz: creepage and
// supply agree to round-off level.
constexpr double kCreepageRelTol = 1e-9;
constexpr double kSupplyTol_hz = 1e-9;
constexpr double kTorqueRelTol = 1e-9;
constexpr double kRoundOffRelTol = 1e-12;  // one closed-form expression evaluated twice

// At speed V on the fixed supply f1 (U1 by the V/f law): the fixed-supply model's regime, and the
// controlled regime for the torque it carries.
void expectControlledIsFixedSupplyRegime(const CaseDrive& s, double v, double f1) {
  const DriveModel fixed = onSupply(atSpeed(s.base, v), s.motor, f1, s.motor.voltage(f1));
  const StationaryRegime r = ascendingOf(stationaryRegimes(fixed));
  const ControlledRegime c = controlledRegimeAtTorque(s.base, s.motor, r.motor_torque_nm, v);
  EXPECT_NEAR(c.supply_frequency_hz, f1, kSupplyTol_hz) << "V " << v;
  EXPECT_NEAR(c.supply_voltage_v, s.motor.voltage(f1), kSupplyTol_hz * s.motor.voltage(f1) / f1);
  EXPECT_NEAR(c.regime.creepage, r.creepage, kCreepageRelTol * r.creepage) << "V " << v;
  EXPECT_NEAR(c.regime.motor_torque_nm, r.motor_torque_nm, kTorqueRelTol * r.motor_torque_nm);
  EXPECT_NEAR(c.regime.rotor_speed_rad_s, r.rotor_speed_rad_s, kCreepageRelTol * r.rotor_speed_rad_s);
  EXPECT_DOUBLE_EQ(c.speed_m_s, v);
  EXPECT_DOUBLE_EQ(c.demand_wheelset_torque_nm, r.motor_torque_nm);
  // The slip frequency is the supply less the rotor's electrical frequency.
  EXPECT_NEAR(c.slip_frequency_hz, f1 - s.motor.polePairs() * r.rotor_speed_rad_s / (2 * std::numbers::pi), kSupplyTol_hz);
}

TEST(TractionControl, AtTheNominalSpeedAndSupplyTheControlledRegimeIsTheStationaryOne) {
  const CaseDrive s(referenceCase());
  const double fn = s.motor.nominalSupplyFrequency();
  // The fixed-supply model at the nominal supply is today's drive model: the same regime.
  const StationaryRegime today = ascendingOf(stationaryRegimes(s.base));
  const StationaryRegime fixed = ascendingOf(stationaryRegimes(onSupply(s.base, s.motor, fn, s.motor.voltage(fn))));
  EXPECT_NEAR(fixed.creepage, today.creepage, kCreepageRelTol * today.creepage);
  expectControlledIsFixedSupplyRegime(s, s.base.speed(), fn);
}

TEST(TractionControl, AtOtherSpeedsOnTheScaledSupplyTheControlledRegimeIsTheStationaryOne) {
  const CaseDrive s(referenceCase());
  const double fn = s.motor.nominalSupplyFrequency(), vn = s.base.speed();
  // U/f constant below the base frequency: the supply scaled with the speed (and one above it,
  // in field weakening).
  for (const double ratio : {0.2, 0.5, 0.8, 1.3}) expectControlledIsFixedSupplyRegime(s, ratio * vn, ratio * fn);
  // On a wet rail too (a larger creepage).
  const CaseDrive w(wetConverterCase(0.30));
  expectControlledIsFixedSupplyRegime(w, 0.5 * vn, 0.5 * fn);
}

TEST(TractionControl, WithStatorResistanceTheControlledRegimeIsTheStationaryOneOfItsSupply) {
  // With R1 > 0 the slip-frequency controller's model (the R1 = 0 circuit at the aimed flux)
  // differs from the motor: the supply it sets for a torque C is not the one on which the motor
  // carries C (the motor develops less: 2.6..3.7 % at R1/X = 0.1, U/f constant, no boost). The controlled regime
  // is then the stationary regime of the fixed-supply model on the controller's supply.
  const CaseDrive s(referenceCase(0.1));
  const double fn = s.motor.nominalSupplyFrequency(), vn = s.base.speed();
  for (const double ratio : {0.2, 0.5, 1.0}) {
    const double v = ratio * vn, f1 = ratio * fn;
    const DriveModel fixed = onSupply(atSpeed(s.base, v), s.motor, f1, s.motor.voltage(f1));
    const StationaryRegime r = ascendingOf(stationaryRegimes(fixed));
    const ControlledRegime c = controlledRegimeAtTorque(s.base, s.motor, r.motor_torque_nm, v);
    // The controller's supply, the V/f law's voltage on it, and the regime of the model on it.
    const DriveModel on_controller = onSupply(atSpeed(s.base, v), s.motor, c.supply_frequency_hz, c.supply_voltage_v);
    const StationaryRegime rc = ascendingOf(stationaryRegimes(on_controller));
    EXPECT_NEAR(c.regime.creepage, rc.creepage, kCreepageRelTol * rc.creepage) << "V " << v;
    EXPECT_NEAR(c.regime.motor_torque_nm, rc.motor_torque_nm, kTorqueRelTol * rc.motor_torque_nm);
    EXPECT_NEAR(c.supply_voltage_v, s.motor.voltage(c.supply_frequency_hz), kRoundOffRelTol * c.supply_voltage_v);
    // The open-loop controller under-delivers with R1 > 0: a lower supply and torque than the
    // fixed-supply regime's (here by ~0.04 % in f1 and 2.6..3.7 % in torque), never more.
    EXPECT_LT(c.supply_frequency_hz, f1);
    EXPECT_LT(c.regime.motor_torque_nm, r.motor_torque_nm);
    EXPECT_GT(c.regime.motor_torque_nm, 0.9 * r.motor_torque_nm);
    std::printf("[ figures  ] R1/X 0.1 at %.1f km/h: fixed-supply f1 %.4f Hz carries %.1f N m; controller sets %.4f Hz, "
                "motor carries %.1f N m (%.2f %%)\n",
                v * 3.6, f1, r.motor_torque_nm, c.supply_frequency_hz, c.regime.motor_torque_nm,
                100.0 * (c.regime.motor_torque_nm / r.motor_torque_nm - 1.0));
  }
}

TEST(TractionControl, TheCharacteristicIsConstantTorqueThenConstantPower) {
  const TractionCharacteristic d{29443.0, 19.8333333333333, 1.4};
  const double corner = d.base_speed_m_s / d.demand_ratio;  // V_b / r
  for (const double v : {1.0, 5.0, 0.5 * corner, 0.999 * corner})
    EXPECT_NEAR(d.demand(v), 1.4 * 29443.0, kRoundOffRelTol * 1.4 * 29443.0) << v;
  for (const double v : {1.001 * corner, 25.0, 33.3, 40.0})
    EXPECT_NEAR(d.demand(v) * v, 29443.0 * 19.8333333333333, kRoundOffRelTol * 29443.0 * 19.8333333333333) << v;
  // Continuous at the corner, and through the nominal point (C_n at V_b).
  // A step of 1e-12 either side of the corner changes a continuous demand by ~1e-12 of itself.
  constexpr double kCornerStep = 1e-12, kContinuityRelTol = 1e-9;
  EXPECT_NEAR(d.demand(corner * (1 - kCornerStep)), d.demand(corner * (1 + kCornerStep)), kContinuityRelTol * d.demand(corner));
  EXPECT_NEAR(d.demand(d.base_speed_m_s), 29443.0, kRoundOffRelTol * 29443.0);
  // Non-increasing in V.
  double last = d.demand(1.0);
  for (int k = 1; k <= 400; ++k) {
    const double now = d.demand(1.0 + 0.1 * k);
    EXPECT_LE(now, last);
    last = now;
  }
  // r = 1: constant torque up to V_b exactly.
  const TractionCharacteristic one{29443.0, 19.8333333333333, 1.0};
  EXPECT_DOUBLE_EQ(one.demand(19.8), 29443.0);
  EXPECT_NEAR(one.demand(2 * 19.8333333333333), 0.5 * 29443.0, kRoundOffRelTol * 29443.0);
}

TEST(TractionControl, ADemandBeyondTheAdhesionLimitIsOutsideTheDomainNamingTheSpeed) {
  const CaseDrive s(wetConverterCase(0.30));
  const TractionCharacteristic d{29443.0, 19.8333333333333, 1.4};
  const double v = 20.0 / 3.6;
  const auto adh = s.base.creep().adhesionLimit(v, s.base.staticLoad());
  ASSERT_TRUE(adh.found);
  ASSERT_GT(d.demand(v), 2.0 * s.base.wheelRadius() * adh.force_n);  // the premise: above the limit
  try {
    controlledRegime(s.base, s.motor, d, v);
    FAIL() << "no ValidationError";
  } catch (const ValidationError& e) {
    EXPECT_TRUE(e.outsideDomain());
    EXPECT_EQ(e.field(), "speed");
  }
  // Just below the limit it is a regime on the ascending branch, carrying the demand.
  const double below = 0.99 * 2.0 * s.base.wheelRadius() * adh.force_n;
  const ControlledRegime c = controlledRegimeAtTorque(s.base, s.motor, below, v);
  EXPECT_TRUE(c.regime.ascending);
  EXPECT_NEAR(c.regime.motor_torque_nm, below, kTorqueRelTol * below);
  EXPECT_LT(c.regime.creepage, adh.creepage);
}

TEST(TractionControl, BadParametersNameTheirField) {
  const auto demandField = [](TractionCharacteristic d) { return rejectedField([&] { d.validate(); }); };
  EXPECT_EQ(demandField({0.0, 19.8, 1.0}), "drive.nominal_wheelset_torque");
  EXPECT_EQ(demandField({29443.0, -1.0, 1.0}), "drive.nominal_speed");
  EXPECT_EQ(demandField({29443.0, 19.8, 0.0}), "demand");
  EXPECT_EQ(demandField({29443.0, 19.8, 2.6}), "demand");
  EXPECT_EQ(demandField({29443.0, 19.8, std::nan("")}), "demand");
  EXPECT_EQ(demandField({29443.0, 19.8, 1.4}), "");

  const auto controlField = [](void (*edit)(ControlParameters&)) {
    ControlParameters p;
    edit(p);
    return rejectedField([&] { p.validate(); });
  };
  EXPECT_EQ(controlField([](ControlParameters& p) { p.speed_filter_time_constant_s = 0; }), "control.speed_filter_time_constant");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.torque_ramp_time_s = -1; }), "control.torque_ramp_time");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.anti_slip_creepage = 0; }), "control.anti_slip_creepage");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.anti_slip_creepage_rate_per_s = -0.1; }), "control.anti_slip_creepage_rate");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.anti_slip_reduction_rate_per_s = 0; }), "control.anti_slip_reduction_rate");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.anti_slip_recovery_rate_per_s = 0; }), "control.anti_slip_recovery_rate");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.anti_slip_min_factor = 1.0; }), "control.anti_slip_min_factor");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.anti_slip_min_factor = -0.1; }), "control.anti_slip_min_factor");
  EXPECT_EQ(controlField([](ControlParameters& p) { p.torque_ramp_time_s = 0; }), "");
  // Through the parameter table: the key's name.
  const ParameterTable t = parameterTable(referenceCase());
  EXPECT_EQ(rejectedField([&] { ControlParameters::fromTable(t.with("control.anti_slip_min_factor", 1.5)); }),
            "control.anti_slip_min_factor");

  const auto harmonicField = [](TorqueHarmonics h) { return rejectedField([&] { h.validate(); }); };
  EXPECT_EQ(harmonicField({-0.01, 0.0}), "converter.harmonic6_amplitude");
  EXPECT_EQ(harmonicField({0.02, 1.0}), "converter.harmonic12_amplitude");
  EXPECT_EQ(harmonicField({0.6, 0.5}), "converter.harmonic6_amplitude");  // the torque would change sign
  EXPECT_EQ(harmonicField({0.02, 0.01}), "");
  EXPECT_EQ(rejectedField([&] { TorqueHarmonics::fromTable(t.with("converter.harmonic12_amplitude", -1.0)); }),
            "converter.harmonic12_amplitude");
  // The controlled regime's own input.
  const CaseDrive s(referenceCase());
  EXPECT_EQ(rejectedField([&] { controlledRegimeAtTorque(s.base, s.motor, 0.0, 10.0); }), "demand_torque");
}

}  // namespace
}  // namespace wheelset
