// The Campbell diagram of the converter-fed drive (MODEL.md §5b, campbell.hpp): every crossing
// satisfies f_mode(V*) = k f1(V*) with f1 by the closed form of the slip-frequency control (Kloss
// without stator resistance, written out here from the motor's parameters, not SupplyMotor's code)
// and f_mode from a fresh linearisation at V*; the crossing speed against its closed form; the
// wet-rail reference's 6 f1 x torsion 1 crossing; the harmonic response linear in the harmonic's
// amplitude; adhesion-limited points flagged where the demand exceeds the adhesion limit.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>
#include <string>

#include "converter_case.hpp"
#include "rejected_field.hpp"
#include "wheelset/case/analyses.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

using CaseDrive = ConverterCase;

AnalysisCase wetCase(double mu_s = 0.30) { return wetConverterCase(mu_s); }

// The slip-frequency control in closed form, R1 = 0 (MODEL.md §5b), from the motor's nominal data
// alone: the Kloss motor through the nominal point (ideal rolling at V_n, slip s_n, torque C_n) has
// s_k = s_n (rho + sqrt(rho^2 - 1)), rho = C_k / C_n, and Omega_sync = i V_n / (R_ref (1 - s_n));
// f_n = p Omega_sync / 2 pi. Under U/f constant the torque is C = 2 C_k u / (1 + u^2) with
// u = f2 / (s_k f_n); above the base frequency f_b (U constant) C_k scales as (f_b / f1)^2. The
// stable-branch inverse: u = (C_k / C) (1 - sqrt(1 - (C / C_k)^2)).
struct ClosedFormControl {
  double p, i, radius, c_k, f_k, f_b;
  explicit ClosedFormControl(const CaseDrive& s) {
    const MotorParameters m = MotorParameters::fromTable(s.t);
    p = s.t.get("motor.pole_pairs", "1");
    i = m.gear_ratio;
    radius = m.reference_wheel_radius_m;
    const double rho = m.breakdown_torque_ratio;
    c_k = rho * m.nominal_wheelset_torque_nm / i;  // at the motor shaft
    const double s_k = m.nominal_slip * (rho + std::sqrt(rho * rho - 1.0));
    const double omega_sync = i * m.nominal_speed_m_s / (m.reference_wheel_radius_m * (1.0 - m.nominal_slip));
    f_k = s_k * p * omega_sync / (2 * pi);
    f_b = s.t.get("motor.base_frequency", "Hz");
  }
  double slipFrequency(double shaft_torque_nm, double f1_hz) const {
    const double ck = f1_hz > f_b ? c_k * (f_b / f1_hz) * (f_b / f1_hz) : c_k;
    const double x = shaft_torque_nm / ck;
    return f_k * (1.0 - std::sqrt(1.0 - x * x)) / x;
  }
  // f1 = p i V (1 + s0) / (2 pi R) + f2(C, f1): a fixed point through C_k(f1) above f_b (f2 is ~1 %
  // of f1 and varies slowly with it: the iteration contracts by ~f2 / f1 per pass).
  double supplyFrequency(double wheelset_torque_nm, double v, double s0) const {
    const double rotor_hz = p * i * v * (1.0 + s0) / (2 * pi * radius);
    double f1 = rotor_hz;
    for (int k = 0; k < 60; ++k) f1 = rotor_hz + slipFrequency(wheelset_torque_nm / i, f1);
    return f1;
  }
};

// The torque the Campbell point carries at V: the demand, or (1 - margin) of the adhesion limit.
double carriedTorque(const CaseDrive& s, const TractionCharacteristic& d, double v, double margin, bool limited) {
  if (!limited) return d.demand(v);
  const auto adh = s.base.creep().adhesionLimit(v, s.base.staticLoad());
  return (1.0 - margin) * 2.0 * s.base.wheelRadius() * adh.force_n;
}

TEST(Campbell, EachCrossingIsAModeAtAHarmonicOfTheClosedFormSupply) {
  const CaseDrive s(wetCase());
  const TractionCharacteristic d = s.demand(1.0);
  CampbellOptions o;  // 5..120 km/h, 200 speeds
  const CampbellDiagram g = campbellDiagram(s.base, s.motor, d, TorqueHarmonics{0.02, 0.01}, o);
  ASSERT_GE(g.crossings.size(), 1u);
  const ClosedFormControl cf(s);
  // Closed forms evaluated in double against the solver's (the controller's fixed point is solved
  // to 1e-12 Hz, Newton on the creepage to ~1e-14): round-off level.
  constexpr double kClosedFormRelTol = 1e-9;
  // The closed form's motor is the Kloss motor SupplyMotor is calibrated to: its data agree.
  EXPECT_NEAR(cf.f_k, s.motor.rotorResistance() / (2 * pi * s.motor.leakageInductance()), kClosedFormRelTol * cf.f_k);
  // The bisection stops at 1e-7 m/s; k f1 - f_mode changes by ~17 Hz (k = 6) or ~34 Hz (k = 12) per
  // m/s, so at the crossing's speed the detuning is < 4e-6 Hz; the closed form reproduces the
  // controller's fixed point to round-off. A crossing misplaced by one grid step (0.16 m/s) would be
  // off by ~3 Hz.
  constexpr double kCrossingDetuningTol_hz = 1e-5;
  // Two routes to the mode's frequency at V* (the diagram's and a fresh model's): the same
  // regime and linearisation up to the supply's round-off: agree to round-off of the eigen-solver.
  constexpr double kModeRoutesTol_hz = 1e-7;
  // V* from the closed form with the mode frequency at V*: the detuning tolerance over the slope.
  constexpr double kCrossingSpeedTol_m_s = 1e-6;
  for (const CampbellCrossing& x : g.crossings) {
    const double v = x.speed_m_s;
    const double torque = carriedTorque(s, d, v, o.adhesion_margin, x.adhesion_limited);
    const auto carrying = regimesAtTorque(atSpeed(s.base, v), torque);
    const StationaryRegime* asc = nullptr;
    for (const auto& r : carrying)
      if (r.ascending) asc = &r;
    ASSERT_NE(asc, nullptr) << v;
    const double s0 = asc->creepage;
    const double f1 = cf.supplyFrequency(torque, v, s0);
    EXPECT_NEAR(x.supply_frequency_hz, f1, kClosedFormRelTol * f1) << x.mode << " at " << v * 3.6 << " km/h";
    // Route 2: a fresh model on that supply, its regime and its eigenvalues.
    const DriveModel m = onSupply(atSpeed(s.base, v), s.motor, f1, s.motor.voltage(f1));
    const StationaryRegime* best = nullptr;
    const auto balanced = stationaryRegimes(m);
    for (const auto& r : balanced)
      if (r.ascending && (!best || std::abs(r.creepage - s0) < std::abs(best->creepage - s0))) best = &r;
    ASSERT_NE(best, nullptr);
    EXPECT_NEAR(best->creepage, s0, kClosedFormRelTol * s0);  // R1 = 0: the controlled supply carries the torque
    const StabilityResult st = linearStability(m, *best);
    const DriveEigenmode* mode = st.mode(x.mode);
    ASSERT_NE(mode, nullptr) << x.mode << " at " << v * 3.6 << " km/h";
    const double f_mode = mode->frequency_hz;
    EXPECT_NEAR(f_mode, x.frequency_hz, kModeRoutesTol_hz) << x.mode;
    EXPECT_NEAR(f_mode, x.order * f1, kCrossingDetuningTol_hz) << x.order << " f1 x " << x.mode << " at " << v * 3.6;
    const double f2 = cf.slipFrequency(torque / cf.i, f1);
    const double v_closed = (f_mode / x.order - f2) * 2 * pi * cf.radius / (cf.p * cf.i * (1.0 + s0));
    EXPECT_NEAR(v, v_closed, kCrossingSpeedTol_m_s) << x.order << " f1 x " << x.mode;
    std::printf("[ figures  ] crossing %2d f1 x %-11s at %8.4f km/h: f_mode %.4f Hz, k f1 %.4f Hz (closed form), "
                "V*_closed - V* = %.2g m/s, zeta %.4f, traction %.3g N, coupling %.3g N m%s\n",
                x.order, x.mode.c_str(), v * 3.6, f_mode, x.order * f1, v_closed - v, x.damping_ratio,
                x.response.traction_amplitude_n, x.response.coupling_amplitude_nm,
                x.adhesion_limited ? " (adhesion-limited)" : "");
  }
}

TEST(Campbell, TheWetReferenceHasASixthHarmonicTorsionCrossingAtLowSpeed) {
  const CaseDrive s(wetCase(0.30));
  const CampbellDiagram g = campbellDiagram(s.base, s.motor, s.demand(1.0), TorqueHarmonics{0.02, 0.01}, CampbellOptions{});
  // The bisection's detuning at the crossing (see EachCrossingIsAModeAtAHarmonicOfTheClosedFormSupply).
  constexpr double kCrossingDetuningTol_hz = 1e-5;
  int found = 0;
  for (const CampbellCrossing& x : g.crossings)
    if (x.order == 6 && x.mode == "torsion 1") {
      ++found;
      // A trend check: torsion 1 (~55 Hz) meets 6 f1 where f1 ~ 9.2 Hz, i.e. ~10 km/h at the
      // wet rail's slip frequency and creepage.
      EXPECT_GT(x.speed_m_s * 3.6, 8.0);
      EXPECT_LT(x.speed_m_s * 3.6, 13.0);
      EXPECT_NEAR(x.frequency_hz, 6.0 * x.supply_frequency_hz, kCrossingDetuningTol_hz);
      EXPECT_GT(x.frequency_hz, 50.0);
      EXPECT_LT(x.frequency_hz, 60.0);
    }
  EXPECT_EQ(found, 1);
}

TEST(Campbell, TheHarmonicResponseIsLinearInTheHarmonicsAmplitude) {
  AnalysisCase c = wetCase();
  const CaseDrive s(c);
  c.overrides["converter.harmonic6_amplitude"] = 0.05;  // 2.5 x the set's 0.02
  const TorqueHarmonics set = TorqueHarmonics::fromTable(s.t), more = TorqueHarmonics::fromTable(parameterTable(c));
  ASSERT_DOUBLE_EQ(more.order6_amplitude, 2.5 * set.order6_amplitude);
  constexpr double kLinearScalingRelTol = 1e-12;  // |H| a_k C: a product, exact to round-off
  for (const double v_kmh : {5.0, 10.5, 40.0}) {
    const double v = v_kmh / 3.6;
    const CampbellPoint a = campbellPoint(s.base, s.motor, s.demand(1.0), set, v, 0.02);
    const CampbellPoint b = campbellPoint(s.base, s.motor, s.demand(1.0), more, v, 0.02);
    ASSERT_GT(a.harmonic[0].traction_amplitude_n, 0.0);
    EXPECT_NEAR(b.harmonic[0].traction_amplitude_n / a.harmonic[0].traction_amplitude_n, 2.5, 2.5 * kLinearScalingRelTol);
    EXPECT_NEAR(b.harmonic[0].coupling_amplitude_nm / a.harmonic[0].coupling_amplitude_nm, 2.5, 2.5 * kLinearScalingRelTol);
    EXPECT_NEAR(b.harmonic[0].torque_amplitude_nm, 0.05 * a.demand_wheelset_torque_nm / s.base.gearRatio(),
                kLinearScalingRelTol * b.harmonic[0].torque_amplitude_nm);
    // The 12 f1 order is untouched, and the modes do not depend on the harmonics.
    EXPECT_DOUBLE_EQ(b.harmonic[1].traction_amplitude_n, a.harmonic[1].traction_amplitude_n);
    EXPECT_DOUBLE_EQ(b.mode_hz[1], a.mode_hz[1]);
  }
}

TEST(Campbell, PointsAreAdhesionLimitedWhereTheDemandExceedsTheAdhesionLimit) {
  const CaseDrive s(wetCase(0.30));
  const TractionCharacteristic d = s.demand(1.4);
  CampbellOptions o;
  o.speeds = 47;  // 5..120 km/h every 2.5 km/h
  const CampbellDiagram g = campbellDiagram(s.base, s.motor, d, TorqueHarmonics{0.02, 0.01}, o);
  // A demand within this fraction of the adhesion limit may fall either way (the regime's
  // existence is decided by a root search); no grid point comes that close here.
  constexpr double kBoundaryRelGap = 1e-6;
  constexpr double kCarriedTorqueRelTol = 1e-9;  // the regime's motor torque: Newton to round-off
  int limited = 0, free = 0;
  for (const CampbellPoint& p : g.points) {
    const auto adh = s.base.creep().adhesionLimit(p.speed_m_s, s.base.staticLoad());
    ASSERT_TRUE(adh.found);
    const double limit = 2.0 * s.base.wheelRadius() * adh.force_n, demand = d.demand(p.speed_m_s);
    ASSERT_GT(std::abs(demand / limit - 1.0), kBoundaryRelGap) << p.speed_m_s;
    EXPECT_EQ(p.adhesion_limited, demand > limit) << p.speed_m_s * 3.6 << " km/h";
    const double carried = p.adhesion_limited ? (1.0 - o.adhesion_margin) * limit : demand;
    EXPECT_NEAR(p.demand_wheelset_torque_nm, carried, kCarriedTorqueRelTol * carried) << p.speed_m_s * 3.6 << " km/h";
    (p.adhesion_limited ? limited : free) += 1;
  }
  // Both kinds occur: 1.4 C_n exceeds the wet rail's limit at low speed, the constant-power
  // demand falls below it at high speed.
  EXPECT_GT(limited, 0);
  EXPECT_GT(free, 0);
  // The dry rail carries 1.4 C_n at every speed: nothing is limited.
  const CaseDrive sd(dryConverterCase());
  const CampbellDiagram gd = campbellDiagram(sd.base, sd.motor, sd.demand(1.4), TorqueHarmonics{0.02, 0.01}, o);
  for (const CampbellPoint& p : gd.points) EXPECT_FALSE(p.adhesion_limited) << p.speed_m_s * 3.6 << " km/h";
}

TEST(Campbell, BadOptionsNameTheirField) {
  const CaseDrive s(wetCase());
  const auto run = [&](const CampbellOptions& o) {
    return rejectedField([&] { campbellDiagram(s.base, s.motor, s.demand(1.0), TorqueHarmonics{}, o); });
  };
  CampbellOptions o;
  o.speeds = 1;
  EXPECT_EQ(run(o), "speeds.count");
  o = CampbellOptions{};
  o.speed_min_m_s = 0.5;
  EXPECT_EQ(run(o), "speeds.min");
  o = CampbellOptions{};
  o.speed_max_m_s = o.speed_min_m_s;
  EXPECT_EQ(run(o), "speeds.max");
  o = CampbellOptions{};
  o.adhesion_margin = 0.0;
  EXPECT_EQ(run(o), "adhesion_margin");
  o = CampbellOptions{};
  o.speeds = 3;
  EXPECT_EQ(run(o), "");
}

TEST(Campbell, ACancelledTokenStopsTheDiagramBetweenSpeeds) {
  const CaseDrive s(wetCase());
  std::atomic<int> calls{0};
  constexpr int kCancelAtCall = 5;  // the fifth speed of 200: well inside the grid
  const CancellationToken token;
  token.setProbe([&] { return ++calls >= kCancelAtCall; }, "the test's probe");
  const CancellationScope scope(&token);
  EXPECT_THROW(campbellDiagram(s.base, s.motor, s.demand(1.0), TorqueHarmonics{}, CampbellOptions{}), CancelledError);
  EXPECT_EQ(calls.load(), kCancelAtCall);  // one check per speed: stopped there, not after the grid
}

TEST(Campbell, TheAnalysisRefusesMoreSpeedsThanItsBoundBeforeAnyWork) {
  AnalysisCase c;
  c.rail_condition = RailCondition::kWet;
  c.static_friction = 0.30;
  constexpr int kFarTooMany = 1000000;  // beyond the analysis's bound and the diagram's own
  const AnalysisOptions too_many({{"speeds", "1.4:30:" + std::to_string(kFarTooMany)}}, "--");
  std::string field;
  try {
    runAnalysis(AnalysisKind::kCampbell, c, too_many);
  } catch (const ValidationError& e) {
    field = e.field();
  }
  EXPECT_EQ(field.rfind("--speeds", 0), 0u) << field;
}

}  // namespace
}  // namespace wheelset
