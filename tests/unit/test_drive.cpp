// Longitudinal drive dynamics (MODEL.md §5): stationary regimes, the exact Jacobian against
// finite differences, stability on both branches and at the adhesion limit, free motion and
// limit cycles, the energy balance, Hopf diagrams, and the forced response (time domain vs
// linearised, the coupling torque from the states and in its quasi-static limit). The
// comparisons with the published figures are recorded, not tuned to.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <numbers>

#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

DriveParameters referenceDrive() { return DriveParameters::fromTable(ParameterTable::reference()); }

// The reference drive with no structural damping (coupling, guidance, torsion modes).
DriveModel undamped(RailCondition c = RailCondition::kDry, std::optional<double> mu = std::nullopt) {
  DriveParameters d = referenceDrive();
  d.coupling_damping_degree = d.guidance_damping_degree = 0.0;
  WheelsetParameters w = WheelsetParameters::reference();
  w.modal_damping_ratio = 0.0;
  return DriveModel::reference(c, mu, &d, &w);
}

DriveModel atSpeed(const DriveModel& m, double v) {
  DriveParameters d = m.drive();
  d.speed_m_s = v;
  return m.withDrive(d);
}

TEST(Stationary, RegimesBalanceTheTorqueAndAreFixedPoints) {
  // Newton to 1e-14 in creepage: residual torque ~ slope x 1e-14, far below 1e-6 N m.
  constexpr double kTorqueResidualTol_nm = 1e-6;
  // Derivative at the fixed point relative to the state's natural scales (round-off).
  constexpr double kFixedPointRelTol = 1e-9;
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  const auto regimes = stationaryRegimes(m);
  ASSERT_EQ(regimes.size(), 1u);  // constant supply at V_n: one regime, on the ascending branch
  const StationaryRegime& r = regimes[0];
  EXPECT_TRUE(r.ascending);
  EXPECT_LT(std::abs(r.residual_nm), kTorqueResidualTol_nm);
  const auto dy = m.derivative<double>(r.state, m.staticLoad(), m.staticLoad());
  const double scale = r.wheel_speed_rad_s * 1e3;  // rad/s^2 scale of the accelerations
  for (int k = 0; k < DriveModel::kStates; ++k) EXPECT_LT(std::abs(dy[k]), kFixedPointRelTol * scale) << "state " << k;
}

// Power balance of a stationary regime, from the model's own state and outputs: the motor
// delivers C_m w_m, the bogie receives T V (T the force in the guidance), the contacts
// dissipate sum_j F_j w_j (w_j = s_j V the slip velocity). So the wheelset's efficiency is
// T V / (C_m w_m) = 1 / (1 + s); MODEL.md's 1 - s is its first-order form (they differ by
// s^2 / (1 + s)), which bounds what the reported efficiency may differ from the balance.
struct PowerBalanceCheck {
  double motor_w, vehicle_w, slip_w;
};
PowerBalanceCheck powerBalance(const DriveModel& m, const StationaryRegime& r) {
  const double q0 = m.staticLoad(), v = m.speed(), i = m.gearRatio();
  const auto o = m.outputs<double>(r.state, q0, q0);
  const double rotor_speed = i * v / m.wheelRadius() + r.state[DriveModel::kRotorSpeed];
  return {o.motor_torque_wheelset / i * rotor_speed, o.traction_force_n * v,
          v * (o.friction1_n * o.creepage1 + o.friction2_n * o.creepage2)};
}

TEST(Stationary, EfficiencyIsThePowerBalance) {
  // Torque residual <= 1e-6 N m against ~1e5 N m, and round-off: the balance closes to 1e-9.
  constexpr double kPowerBalanceRelTol = 1e-9;
  const DriveModel nominal = DriveModel::reference(RailCondition::kDry);
  const DriveModel limit = atSpeed(nominal, speedAtCreepageRatio(nominal, 1.0));
  const DriveModel beyond = atSpeed(nominal, speedAtCreepageRatio(nominal, 2.0));
  for (const DriveModel* m : {&nominal, &limit, &beyond}) {
    const StationaryRegime r = stationaryRegimes(*m).back();
    const PowerBalanceCheck p = powerBalance(*m, r);
    const double s = r.creepage, eta = p.vehicle_w / p.motor_w;
    std::cout << "creepage " << s << ": motor " << p.motor_w << " W, vehicle " << p.vehicle_w << " W, slip "
              << p.slip_w << " W, efficiency " << eta << " (reported " << r.efficiency << ")\n";
    EXPECT_NEAR((p.motor_w - p.vehicle_w - p.slip_w) / p.motor_w, 0.0, kPowerBalanceRelTol) << s;
    EXPECT_NEAR(eta * (1 + s), 1.0, kPowerBalanceRelTol) << s;
    EXPECT_LE(std::abs(r.efficiency - eta), s * s) << s;  // first order in s
  }
}

TEST(Stationary, PrescribedTorqueHasTwoRootsBelowTheAdhesionLimitAndNoneAbove) {
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  const auto adh = m.creep().adhesionLimit(m.speed(), m.staticLoad());
  const double limit = 2 * m.wheelRadius() * adh.force_n;
  const auto two = regimesAtTorque(m, 0.8 * limit);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_TRUE(two[0].ascending);
  EXPECT_FALSE(two[1].ascending);
  EXPECT_LT(two[0].creepage, adh.creepage);
  EXPECT_GT(two[1].creepage, adh.creepage);
  for (const auto& r : two) EXPECT_LT(std::abs(r.residual_nm), 1e-6);
  EXPECT_TRUE(regimesAtTorque(m, 1.01 * limit).empty());
}

TEST(Stationary, NominalTorqueSpeedRisesWithTheStaticFriction) {
  // More friction, less creepage for the nominal torque, so the rotor's nominal speed is
  // reached at a higher running speed; below the adhesion of the nominal torque, none.
  double previous = 0;
  for (double mu : {0.3, 0.35, 0.45, 0.55}) {
    const auto p = nominalTorqueSpeed(DriveModel::reference(RailCondition::kDry, mu));
    ASSERT_TRUE(p.achievable) << mu;
    EXPECT_GT(p.speed_m_s, previous);
    EXPECT_LT(p.speed_m_s, published::kNominalSpeedKmh / 3.6);
    previous = p.speed_m_s;
  }
  EXPECT_FALSE(nominalTorqueSpeed(DriveModel::reference(RailCondition::kDry, 0.2)).achievable);
}

TEST(Stationary, NominalTorquePointEfficiencyIsThePowerBalance) {
  // At the nominal-torque point the rotor turns at its nominal speed w_n and the creep forces
  // carry the nominal wheelset torque C_n: the motor delivers C_n w_n / i, the vehicle receives
  // (C_n / R) V. Their ratio is 1 / (1 + s) (the fixed point v = v_ideal / (1 + s) is
  // converged to 1e-12); the reported 1 - s agrees to first order in s.
  constexpr double kFixedPointRelTol = 1e-10;
  // The ascending-branch creepage is bisected to 1e-15 (absolute): torque to ~1e-12 relative.
  constexpr double kTorqueRelTol = 1e-10;
  for (double mu : {0.3, 0.55}) {
    const DriveModel m = DriveModel::reference(RailCondition::kDry, mu);
    const auto p = nominalTorqueSpeed(m);
    ASSERT_TRUE(p.achievable) << mu;
    const double cn = m.motor().parameters().nominal_wheelset_torque_nm, r = m.wheelRadius();
    EXPECT_NEAR(2 * r * m.creep().force(p.creepage, p.speed_m_s, m.staticLoad()) / cn, 1.0, kTorqueRelTol);
    const double motor_w = cn * m.nominalRotorSpeed() / m.gearRatio(), vehicle_w = cn / r * p.speed_m_s;
    const double eta = vehicle_w / motor_w;
    EXPECT_NEAR(eta * (1 + p.creepage), 1.0, kFixedPointRelTol) << mu;
    EXPECT_LE(std::abs(p.efficiency - eta), p.creepage * p.creepage) << mu;
  }
}

TEST(Stationary, NominalTorqueSpeedsQuotedInTheReadme) {
  // README, drive reference results: 71.2 / 70.5 km/h at dry mu_s 0.55 / 0.30 (published
  // 71.4 km/h). Pinned to half a unit of the quoted last digit.
  constexpr double kQuotedSpeedTol_kmh = 0.05;
  EXPECT_NEAR(nominalTorqueSpeed(DriveModel::reference(RailCondition::kDry, 0.55)).speed_m_s * 3.6, 71.2,
              kQuotedSpeedTol_kmh);
  EXPECT_NEAR(nominalTorqueSpeed(DriveModel::reference(RailCondition::kDry, 0.30)).speed_m_s * 3.6, 70.5,
              kQuotedSpeedTol_kmh);
}

TEST(Stationary, EquivalentCircuitMotorGivesTheKlossRegimeWithoutStatorResistance) {
  // Two routes to the motor torque: identical regimes for R1 = 0; a stator resistance lowers
  // the motor's torque near synchronism, so the regime moves to a smaller creepage.
  constexpr double kSameRegimeRelTol = 1e-9;  // Newton to 1e-14, torques equal to round-off
  const DriveModel kloss = DriveModel::reference(RailCondition::kDry);
  auto c = EquivalentCircuitMotor::matchingKloss(kloss.motor(), 2, 1000.0);
  const DriveModel circuit = kloss.withMotorCircuit(c);
  const double s_kloss = stationaryRegimes(kloss).front().creepage;
  EXPECT_NEAR(stationaryRegimes(circuit).front().creepage / s_kloss, 1.0, kSameRegimeRelTol);
  EXPECT_NEAR(circuit.nominalRotorSpeed() / kloss.nominalRotorSpeed(), 1.0, kSameRegimeRelTol);
  c.stator_resistance_ohm = 0.3 * c.leakage_reactance_ohm;
  EXPECT_LT(stationaryRegimes(kloss.withMotorCircuit(c)).front().creepage, s_kloss);
}

TEST(Linearisation, DualNumberJacobianMatchesFiniteDifferences) {
  // Central differences with relative step 1e-6: truncation ~1e-12, round-off ~1e-10 of the
  // entries' scale.
  constexpr double kJacobianRelTol = 1e-5;
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  const StationaryRegime r = stationaryRegimes(m)[0];
  const LinearDrive lin = linearise(m, r);
  const double q0 = m.staticLoad();
  for (int k = 0; k < 11; ++k) {
    const double x = k < 9 ? r.state[k] : q0;
    const double h = 1e-6 * std::max(std::abs(x), k < 9 ? 1e-3 : 1.0);
    auto eval = [&](double delta) {
      DriveModel::State<double> y = r.state;
      double q1 = q0, q2 = q0;
      if (k < 9) y[k] += delta;
      else (k == 9 ? q1 : q2) += delta;
      return m.derivative<double>(y, q1, q2);
    };
    const DriveModel::State<double> fd = (eval(h) - eval(-h)) / (2 * h);
    const auto exact = k < 9 ? DriveModel::State<double>(lin.a.col(k)) : DriveModel::State<double>(lin.b.col(k - 9));
    EXPECT_LT((fd - exact).norm(), kJacobianRelTol * std::max(1.0, exact.norm())) << "column " << k;
  }
}

TEST(Stability, AscendingBranchIsStableAndDescendingUnstableWithoutDamping) {
  const DriveModel base = undamped();
  const StationaryRegime asc = stationaryRegimes(base)[0];
  EXPECT_TRUE(asc.ascending);
  EXPECT_EQ(linearStability(base, asc).classification, StabilityClass::kAsymptoticallyStable);
  // Beyond the adhesion limit: the regime at twice the adhesion creepage.
  const DriveModel beyond = atSpeed(base, speedAtCreepageRatio(base, 2.0));
  const auto regimes = stationaryRegimes(beyond);
  ASSERT_FALSE(regimes.empty());
  EXPECT_FALSE(regimes.back().ascending);
  EXPECT_EQ(linearStability(beyond, regimes.back()).classification, StabilityClass::kUnstable);
}

TEST(Stability, AtTheAdhesionLimitTheReboundPairIsCritical) {
  // dF/ds = 0 decouples the rebound from the torsion; undamped, it oscillates at
  // sqrt(2 k_y / m_w) with zero real part.
  constexpr double kCriticalDampingRatio = 1e-7;  // adhesion-limit creepage located to 1e-10
  constexpr double kReboundRelTol = 1e-6;
  const DriveModel base = undamped();
  const DriveModel m = atSpeed(base, speedAtCreepageRatio(base, 1.0));
  const StationaryRegime r = stationaryRegimes(m).front();
  const StabilityResult st = linearStability(m, r, kCriticalDampingRatio);
  const auto* reb = st.mode("rebound");
  ASSERT_NE(reb, nullptr);
  EXPECT_LT(std::abs(reb->damping_ratio), kCriticalDampingRatio);
  const double closed_form =
      std::sqrt(2 * m.drive().guidance_stiffness_n_m / m.drive().wheelset_mass_kg) / (2 * pi);
  EXPECT_NEAR(reb->frequency_hz / closed_form, 1.0, kReboundRelTol);
  EXPECT_EQ(st.classification, StabilityClass::kSimplyStable);
}

TEST(Stability, RecordsTheReboundAndRotorFrequencies) {
  // Published: rebound 19.8 Hz (34.4 Hz with k_y = 60 MN/m), rotor + shaft 22.5 Hz. k_a is
  // calibrated to the undamped, creep-free 22.5 Hz; m_w and k_y were derived from the rebound
  // figures. The frequencies of the full linearised drive at the adhesion limit are recorded.
  constexpr double kRecordBand = 0.05;  // the coupled modes stay within 5 % of the figures
  const DriveModel base = DriveModel::reference(RailCondition::kDry);
  EXPECT_NEAR(couplingFrequencies(base.torsion(), base.drive().rotor_inertia_kgm2, base.gearRatio(),
                                  base.couplingStiffness()).front(),
              published::kRotorShaftHz, 1e-9);
  const DriveModel m = atSpeed(base, speedAtCreepageRatio(base, 1.0));
  const StabilityResult st = linearStability(m, stationaryRegimes(m).front());
  std::cout << "linearised drive at the adhesion limit:";
  for (const auto& mode : st.modes) std::cout << " [" << mode.kind << " " << mode.frequency_hz << " Hz, zeta " << mode.damping_ratio << "]";
  std::cout << "\n";
  const auto* reb = st.mode("rebound");
  ASSERT_NE(reb, nullptr);
  RecordProperty("rebound_hz", std::to_string(reb->frequency_hz));
  EXPECT_NEAR(reb->frequency_hz / published::kReboundHz, 1.0, kRecordBand);
  DriveParameters stiff = m.drive();
  stiff.guidance_stiffness_n_m = 60e6;
  const DriveModel ms = m.withDrive(stiff);
  const auto* reb_stiff = linearStability(ms, stationaryRegimes(ms).front()).mode("rebound");
  ASSERT_NE(reb_stiff, nullptr);
  RecordProperty("rebound_stiff_hz", std::to_string(reb_stiff->frequency_hz));
  EXPECT_NEAR(reb_stiff->frequency_hz / published::kReboundStiffGuidanceHz, 1.0, kRecordBand);
  // The rotor against the wheelset: heavily damped by the motor slope, which also lowers it.
  constexpr double kRotorShaftBand = 0.25;
  const auto* rotor = st.mode("rotor-shaft");
  ASSERT_NE(rotor, nullptr);
  RecordProperty("rotor_shaft_hz", std::to_string(rotor->frequency_hz));
  std::cout << "rotor-shaft mode " << rotor->frequency_hz << " Hz, zeta " << rotor->damping_ratio << " (published "
            << published::kRotorShaftHz << " Hz)\n";
  EXPECT_NEAR(rotor->frequency_hz / published::kRotorShaftHz, 1.0, kRotorShaftBand);
}

TEST(FreeMotion, WithoutExcitationAStableRegimeDecays) {
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  FreeMotionOptions o;
  o.duration_s = 2.0;
  const FreeMotionResult f = freeMotion(m, stationaryRegimes(m)[0], o);
  EXPECT_EQ(f.cycle.state, "decays");
  EXPECT_LT(std::abs(f.rebound_m.back()), 1e-6 * std::abs(f.rebound_m.front()));
}

// Beyond the adhesion limit without coupling damping: a torsional limit cycle.
struct Unstable {
  DriveModel model;
  StationaryRegime regime;
};
Unstable unstableRegime() {
  DriveParameters d = referenceDrive();
  d.coupling_damping_degree = 0.0;
  const double mu = staticFrictionForNominalAdhesionLimit(RailCondition::kDry);
  const DriveModel base = DriveModel::reference(RailCondition::kDry, mu, &d);
  const DriveModel m = atSpeed(base, speedAtCreepageRatio(base, 2.0));
  return {m, stationaryRegimes(m).back()};
}

TEST(FreeMotion, BeyondTheAdhesionLimitATorsionalLimitCycleForms) {
  const Unstable u = unstableRegime();
  ASSERT_EQ(linearStability(u.model, u.regime).classification, StabilityClass::kUnstable);
  const FreeMotionResult f = freeMotion(u.model, u.regime);
  std::cout << "limit cycle: " << f.cycle.state << ", " << f.cycle.mode << " at " << f.cycle.frequency_hz
            << " Hz, twist " << f.cycle.twist_amplitude_rad << " rad, rebound " << f.cycle.rebound_amplitude_m
            << " m, traction " << f.cycle.traction_amplitude_n << " N\n";
  EXPECT_TRUE(f.cycle.exists);
  EXPECT_EQ(f.cycle.mode, "torsion");
  const auto* tor = linearStability(u.model, u.regime).mode("torsion 1");
  ASSERT_NE(tor, nullptr);
  EXPECT_NEAR(f.cycle.frequency_hz / tor->frequency_hz, 1.0, 0.05);  // near the first torsion mode
}

TEST(FreeMotion, EnergyInputEqualsDissipationOverTheLimitCycle) {
  // RK4 (h = 2e-5 s) + Simpson: the energy identity holds to the integration error, and over
  // many periods of a limit cycle (energy bounded) input and dissipation agree.
  constexpr double kIdentityRelTol = 1e-6;
  // Over a whole number of periods (~110, from the measured cycle frequency, good to ~1e-4)
  // the energy returns to its value; what remains is the phase error of the period count.
  constexpr double kCycleRelTol = 2e-3;
  const Unstable u = unstableRegime();
  FreeMotionOptions o;
  const FreeMotionResult settle = freeMotion(u.model, u.regime, o);
  ASSERT_TRUE(settle.cycle.exists);
  const double periods = std::round(2.0 * settle.cycle.frequency_hz);
  const EnergyBalance e = energyBalance(u.model, settle.final_state, periods / settle.cycle.frequency_hz, 2e-6);
  std::cout << "energy over " << periods << " cycle periods: input " << e.input_j << " J, dissipated " << e.dissipated_j
            << " J, change " << e.energy_end_j - e.energy_start_j << " J\n";
  EXPECT_GT(e.dissipated_j, 0.0);
  EXPECT_NEAR((e.energy_end_j - e.energy_start_j) - (e.input_j - e.dissipated_j), 0.0, kIdentityRelTol * e.dissipated_j);
  EXPECT_NEAR(e.input_j / e.dissipated_j, 1.0, kCycleRelTol);
}

TEST(Hopf, CouplingDampingRemovesTheLimitCycleBeyondTheHopfPoint) {
  const double mu = staticFrictionForNominalAdhesionLimit(RailCondition::kDry);
  const DriveModel base = DriveModel::reference(RailCondition::kDry, mu);
  FreeMotionOptions o;
  o.duration_s = 25.0;
  const HopfDiagram h = hopfDiagram(base, HopfParameter::kCoupling, {0.0, 0.005, 0.03, 0.06}, 2.0, o);
  std::cout << "Hopf point (coupling damping degree) " << h.hopf_point << " (published 0.01)\n";
  RecordProperty("hopf_point", std::to_string(h.hopf_point));
  for (std::size_t k = 1; k < h.points.size(); ++k)
    EXPECT_LT(h.points[k].max_real_part, h.points[k - 1].max_real_part);  // damping stabilises
  EXPECT_EQ(h.crossing, "Hopf");
  EXPECT_GT(h.hopf_point, 0.005);
  EXPECT_LT(h.hopf_point, 0.03);
  EXPECT_TRUE(h.points[0].cycle.exists);
  EXPECT_GT(h.points[0].cycle.twist_amplitude_rad, h.points[1].cycle.twist_amplitude_rad);  // shrinks towards the Hopf point
  EXPECT_EQ(h.points[2].cycle.state, "decays");
  EXPECT_EQ(h.points[3].cycle.state, "decays");
}

TEST(AdhesionLimitCase, SitsAtTheAdhesionLimitCarryingTheNominalTorque) {
  // The reference forced-response case by its definition: the regime lies on the adhesion
  // limit, its creep forces carry the nominal wheelset torque and the rotor turns at its
  // nominal speed. Then the README's figures (dry, mu_s = 0.2958, 70.12 km/h, creepage
  // 1.82 %), pinned to half a unit of the last quoted digit.
  // mu_s is bisected to 1e-10 and the fixed point of the speed converged to ~1e-10: the
  // torque and the rotor speed then hold to ~1e-9 of their values.
  constexpr double kDefinitionRelTol = 1e-8;
  // Near the creep-force maximum F(s) is flat: the balanced creepage found by Newton and the
  // maximum located by golden section agree to ~sqrt(round-off) (measured 8e-9).
  constexpr double kAdhesionCreepageRelTol = 1e-7;
  constexpr double kQuotedMuTol = 5e-5;          // "0.2958"
  constexpr double kQuotedSpeedTol_kmh = 5e-3;   // "70.12 km/h"
  constexpr double kQuotedCreepageTol_pct = 5e-3;  // "1.82 %"
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.5;  // the loads do not enter these checks
  const AdhesionLimitCase c = adhesionLimitCase(ao);
  const DriveModel& m = c.model;
  const auto adh = m.creep().requireAdhesionLimit(m.speed(), m.staticLoad());
  const double cn = m.motor().parameters().nominal_wheelset_torque_nm;
  const auto precision = std::cout.precision(10);
  std::cout << "adhesion-limit case: mu_s " << c.static_friction << ", " << c.speed_m_s * 3.6
            << " km/h, creepage " << c.regime.creepage << " (maximum at " << adh.creepage << "), torque "
            << c.regime.wheelset_torque_nm << " N m (nominal " << cn << "), rotor " << c.regime.rotor_speed_rad_s
            << " rad/s (nominal " << m.nominalRotorSpeed() << ")\n";
  std::cout.precision(precision);
  EXPECT_NEAR(c.regime.creepage / adh.creepage, 1.0, kAdhesionCreepageRelTol);
  EXPECT_NEAR(2 * m.wheelRadius() * adh.force_n / cn, 1.0, kDefinitionRelTol);
  EXPECT_NEAR(c.regime.wheelset_torque_nm / cn, 1.0, kDefinitionRelTol);
  EXPECT_NEAR(c.regime.rotor_speed_rad_s / m.nominalRotorSpeed(), 1.0, kDefinitionRelTol);
  EXPECT_NEAR(c.static_friction, 0.2958, kQuotedMuTol);
  EXPECT_NEAR(c.speed_m_s * 3.6, 70.12, kQuotedSpeedTol_kmh);
  EXPECT_NEAR(100 * c.regime.creepage, 1.82, kQuotedCreepageTol_pct);
}

// Time domain against linearised on the reference forced-response case (rigid pads, lines
// 0.25 Hz apart, 4 s transient and the 26 s record rounded up to 28 s: whole periods of every
// line, so the RMS differ only by the nonlinearity and the RK4 error). ~1.3 s per run.
std::array<double, kDriveOutputs> timeOverLinearRms(double scale) {
  const AdhesionLimitCase c = adhesionLimitCase();
  const LinearForcedResponse lin = linearForcedResponse(c.model, c.regime, c.loads, scale);
  ForcedResponseOptions fo;
  fo.load_scale = scale;
  fo.transient_s = 4.0;
  fo.record_s = 26.0;
  const ForcedResponse t = forcedResponse(c.model, c.regime, c.loads, fo);
  EXPECT_DOUBLE_EQ(t.record_s, 28.0);  // rounded up to whole 4 s periods
  std::array<double, kDriveOutputs> ratio{};
  const auto precision = std::cout.precision(4);
  std::cout << "load scale " << scale << ": time / linearised RMS - 1:";
  for (int k = 0; k < kDriveOutputs; ++k) {
    ratio[k] = t.channels[k].rms / lin.rms[k];
    std::cout << " " << kDriveOutputNames[k] << " " << ratio[k] - 1;
  }
  std::cout << "\n";
  std::cout.precision(precision);
  return ratio;
}

TEST(ForcedResponse, LinesAtOnceEqualTheLineByLineModalSum) {
  // Two routes to the linearised response: DriveFrequencyResponse::response per line, and the
  // vectorised responseLines over every line; lines and RMS agree to round-off.
  constexpr double kRoundOffRelTol = 1e-12;  // the same sums, in another order of FMAs
  const AdhesionLimitCase c = adhesionLimitCase();
  const DriveFrequencyResponse h(linearise(c.model, c.regime));
  const auto& dq1 = c.loads.at(VerticalOutput::kContactForce, 0);
  const auto& dq2 = c.loads.at(VerticalOutput::kContactForce, 1);
  const std::size_t n = c.loads.frequency_hz.size();
  std::array<std::vector<Complex>, kDriveOutputs> lines;
  std::array<Complex*, kDriveOutputs> out{};
  for (int k = 0; k < kDriveOutputs; ++k) {
    lines[k].resize(n);
    out[k] = lines[k].data();
  }
  constexpr double kScale = 0.5;
  std::array<double, kDriveOutputs> sum{};
  h.responseLines(c.loads.frequency_hz.data(), dq1.data(), dq2.data(), n, kScale, sum, out);
  std::array<double, kDriveOutputs> expected_sum{};
  for (std::size_t i = 0; i < n; ++i) {
    const auto z = h.response(c.loads.frequency_hz[i], dq1[i], dq2[i]);
    for (int k = 0; k < kDriveOutputs; ++k) {
      EXPECT_LE(std::abs(lines[k][i] - kScale * z[k]), kRoundOffRelTol * std::abs(kScale * z[k]))
          << kDriveOutputNames[k] << " line " << i;
      expected_sum[k] += std::norm(kScale * z[k]);
    }
  }
  for (int k = 0; k < kDriveOutputs; ++k) EXPECT_NEAR(sum[k] / expected_sum[k], 1.0, kRoundOffRelTol) << kDriveOutputNames[k];
  // Without line storage the sums are the same.
  std::array<double, kDriveOutputs> rms_only{};
  h.responseLines(c.loads.frequency_hz.data(), dq1.data(), dq2.data(), n, kScale, rms_only, {});
  EXPECT_EQ(rms_only, sum);
}

TEST(ForcedResponse, LinearisedAndTimeDomainAgreeForSmallExcitation) {
  // Load variations scaled to 1 %: the nonlinear terms fall with the scale, measured 1.7e-5
  // (traction force); the bound leaves a factor 3 for other platforms' round-off and small
  // model changes, and lies 60 times below the full-excitation one.
  constexpr double kSmallExcitationRelTol = 5e-5;
  const auto ratio = timeOverLinearRms(0.01);
  for (int k = 0; k < kDriveOutputs; ++k) EXPECT_NEAR(ratio[k], 1.0, kSmallExcitationRelTol) << kDriveOutputNames[k];
}

TEST(ForcedResponse, LinearisedAndTimeDomainAgreeAtFullExcitation) {
  // The full reference excitation (contact-force RMS ~3 % of the wheel load): the nonlinearity
  // of the creep force in the load and the creepage changes the RMS by at most 0.223 %
  // (traction force; measured), the README's "within 0.3 %" is the bound asserted.
  constexpr double kFullExcitationRelTol = 3e-3;
  const auto ratio = timeOverLinearRms(1.0);
  for (int k = 0; k < kDriveOutputs; ++k) EXPECT_NEAR(ratio[k], 1.0, kFullExcitationRelTol) << kDriveOutputNames[k];
}

TEST(ForcedResponse, FrictionAndTractionFollowTheLoadsInClosedFormAtTheAdhesionLimit) {
  // At the adhesion limit dF/ds = 0: the linearised friction force of each wheel is
  // (dF/dQ) dQ_j, whatever the drive does, and the rebound, no longer coupled to the torsion,
  // is the mass m_w on the guidance (2 k_y, 2 c_y) driven by F_1 + F_2, so the traction force
  // line is (2k_y + 2i w c_y) / (2k_y - m_w w^2 + 2i w c_y) (dF/dQ) (dQ_1 + dQ_2).
  // dF/dQ by a central difference (relative step 1e-4: truncation ~1e-8, round-off ~1e-12);
  // the residual dF/ds of the located limit (creepage to ~1e-10) adds < 1e-8.
  constexpr double kClosedFormRelTol = 1e-6;
  for (PadPreset pads : {PadPreset::kRigid, PadPreset::kElastic}) {
    AdhesionLimitOptions ao;
    ao.pads = pads;
    const AdhesionLimitCase c = adhesionLimitCase(ao);
    const DriveModel& m = c.model;
    const double q0 = m.staticLoad(), dq = 1e-4 * q0, s0 = c.regime.creepage, v = m.speed();
    const double dfdq = (m.creep().force(s0, v, q0 + dq) - m.creep().force(s0, v, q0 - dq)) / (2 * dq);
    const double ky2 = 2 * m.drive().guidance_stiffness_n_m, cy2 = 2 * m.guidanceDamping();
    const double mw = m.drive().wheelset_mass_kg;
    double sum[3] = {0, 0, 0};
    const auto& q1 = c.loads.at(VerticalOutput::kContactForce, 0);
    const auto& q2 = c.loads.at(VerticalOutput::kContactForce, 1);
    for (std::size_t n = 0; n < c.loads.frequency_hz.size(); ++n) {
      const double w = 2 * pi * c.loads.frequency_hz[n];
      const Complex rebound = Complex(ky2, w * cy2) / Complex(ky2 - mw * w * w, w * cy2);
      sum[0] += std::norm(rebound * dfdq * (q1[n] + q2[n]));
      sum[1] += std::norm(dfdq * q1[n]);
      sum[2] += std::norm(dfdq * q2[n]);
    }
    const LinearForcedResponse lin = linearForcedResponse(m, c.regime, c.loads);
    EXPECT_NEAR(lin.rms[0] / std::sqrt(0.5 * sum[0]), 1.0, kClosedFormRelTol) << toString(pads) << " traction";
    EXPECT_NEAR(lin.rms[2] / std::sqrt(0.5 * sum[1]), 1.0, kClosedFormRelTol) << toString(pads) << " friction 1";
    EXPECT_NEAR(lin.rms[3] / std::sqrt(0.5 * sum[2]), 1.0, kClosedFormRelTol) << toString(pads) << " friction 2";
  }
}

// The coupling torque from the states, line by line: i T_a = i (k_a + i w c_a) u, u the twist of
// shaft + coupling, and the rotor's equation, i T_a = i C_m - i J_m (i w) w_m, on the state lines
// of a direct solve (i w I - A) X = B dQ; and the lines the response reports (modal route) are
// those of the direct solve.
TEST(ForcedResponse, CouplingTorqueLineIsTheCouplingImpedanceTimesTheTwistLine) {
  // One LU solution on both sides of each identity: round-off, measured up to 5e-12 of the
  // larger torque line (cancellation near the resonances); a factor 20 of room.
  constexpr double kIdentityRelTol = 1e-10;
  // Modal route against the direct solve: measured up to 1.5e-9 of the larger torque line (the
  // route is accepted at 1e-8 of |H|, drive_linear.cpp); a wrong coupling term (gear ratio, c_a)
  // would be off by 0.1 or more.
  constexpr double kModalRouteRelTol = 1e-7;
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 2.0;  // 500 lines up to 1000 Hz: every drive mode and both track peaks
  const AdhesionLimitCase c = adhesionLimitCase(ao);
  const DriveModel& m = c.model;
  const LinearDrive lin = linearise(m, c.regime);
  const LinearForcedResponse r = linearForcedResponse(m, c.regime, c.loads);
  const auto& q1 = c.loads.at(VerticalOutput::kContactForce, 0);
  const auto& q2 = c.loads.at(VerticalOutput::kContactForce, 1);
  const double i = m.gearRatio(), jm = m.drive().rotor_inertia_kgm2;
  ASSERT_GT(m.couplingDamping(), 0.0);  // the reference zeta_a = 0.1: the c_a term is checked too
  double worst_identity = 0, worst_route = 0;
  for (std::size_t n = 0; n < c.loads.frequency_hz.size(); ++n) {
    const double w = 2 * pi * c.loads.frequency_hz[n];
    const Eigen::Vector2cd dq(q1[n], q2[n]);
    const Eigen::Matrix<Complex, 9, 9> z = Complex(0, w) * Eigen::Matrix<Complex, 9, 9>::Identity() - lin.a.cast<Complex>();
    const Eigen::Matrix<Complex, 9, 1> x = z.partialPivLu().solve(lin.b.cast<Complex>() * dq);
    const Eigen::Matrix<Complex, kDriveOutputs, 1> out = lin.c.cast<Complex>() * x + lin.d.cast<Complex>() * dq;
    const Complex coupling = out[kCouplingTorqueChannel], motor = out[kMotorTorqueChannel];
    const Complex from_twist = i * Complex(m.couplingStiffness(), w * m.couplingDamping()) * x[DriveModel::kTwist];
    const Complex from_rotor = motor - i * jm * Complex(0, w) * x[DriveModel::kRotorSpeed];
    const double scale = std::max(std::abs(coupling), std::abs(motor));
    worst_identity = std::max({worst_identity, std::abs(coupling - from_twist) / scale, std::abs(coupling - from_rotor) / scale});
    worst_route = std::max(worst_route, std::abs(r.lines[kCouplingTorqueChannel][n] - coupling) / scale);
    EXPECT_LE(std::abs(coupling - from_twist), kIdentityRelTol * scale) << c.loads.frequency_hz[n] << " Hz";
    EXPECT_LE(std::abs(coupling - from_rotor), kIdentityRelTol * scale) << c.loads.frequency_hz[n] << " Hz";
    EXPECT_LE(std::abs(r.lines[kCouplingTorqueChannel][n] - coupling), kModalRouteRelTol * scale)
        << c.loads.frequency_hz[n] << " Hz";
  }
  std::cout << "coupling torque lines: identities within " << worst_identity << ", modal route within " << worst_route
            << " of the line\n";
}

TEST(ForcedResponse, CouplingTorqueIsTheFrictionTorqueInTheQuasiStaticLimit) {
  // At f -> 0 the rotor and the wheelset are in equilibrium: i T_a = i C_m (no inertia torque) =
  // R (dF_1 + dF_2), and at the adhesion limit (dF/ds = 0) dF_j = (dF/dQ) dQ_j, so each wheel
  // load enters the coupling and motor torques with R dF/dQ. dF/dQ by a central difference as in
  // the closed-form friction check above: 1e-6.
  constexpr double kClosedFormRelTol = 1e-6;
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.5;  // the loads do not enter this check
  const AdhesionLimitCase c = adhesionLimitCase(ao);
  const DriveModel& m = c.model;
  const double q0 = m.staticLoad(), dq = 1e-4 * q0, s0 = c.regime.creepage, v = m.speed();
  const double dfdq = (m.creep().force(s0, v, q0 + dq) - m.creep().force(s0, v, q0 - dq)) / (2 * dq);
  const double expected = m.wheelRadius() * dfdq;
  const DriveFrequencyResponse h(linearise(m, c.regime));
  const auto h0 = h(0.0);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(h0(kCouplingTorqueChannel, j).real() / expected, 1.0, kClosedFormRelTol) << "wheel " << j + 1;
    EXPECT_NEAR(h0(kMotorTorqueChannel, j).real() / expected, 1.0, kClosedFormRelTol) << "wheel " << j + 1;
    EXPECT_NEAR(h0(kCouplingTorqueChannel, j).imag() / expected, 0.0, kClosedFormRelTol) << "wheel " << j + 1;
  }
  // Away from f = 0 the two torques part: the rotor's inertia torque carries the difference.
  const auto h20 = h(20.0);
  EXPECT_GT(std::abs(h20(kCouplingTorqueChannel, 0) - h20(kMotorTorqueChannel, 0)), 0.1 * std::abs(h20(kMotorTorqueChannel, 0)));
}

TEST(ForcedResponse, RecordsTheAdhesionLimitRmsAgainstThePublishedValues) {
  // Published (rigid / elastic pads, damping degrees 0.1): traction force 1.337 / 1.445 kN,
  // motor torque 0.351 / 0.374 kNm, friction 0.914 + 0.800 / 0.755 + 0.634 kN. The values are
  // recorded (and pinned by the regression test); the physics of the friction and traction
  // lines is checked in closed form above. Asserted here: the gap to the published values
  // stays what it is (measured: traction force -34 / -36 %, motor torque -23 / -27 %, friction
  // -20 / -17 % rigid, -5 / +2 % elastic; the roughness spectrum and the track parameters are
  // estimates, to be refined by the identification work), and the published trends: elastic
  // pads raise the traction-force and motor-torque variation and lower the friction
  // variation; wheel 1 above wheel 2.
  constexpr double kDocumentedGap = 0.40;  // |ours / published - 1|, worst measured 0.36
  struct Published { PadPreset pads; double t, m, f1, f2; };
  const Published pub[] = {{PadPreset::kRigid, 1337, 351, 914, 800}, {PadPreset::kElastic, 1445, 374, 755, 634}};
  std::array<double, kDriveOutputs> rms[2];
  for (int k = 0; k < 2; ++k) {
    AdhesionLimitOptions ao;
    ao.pads = pub[k].pads;
    const AdhesionLimitCase c = adhesionLimitCase(ao);
    const LinearForcedResponse lin = linearForcedResponse(c.model, c.regime, c.loads);
    const double theirs[4] = {pub[k].t, pub[k].m, pub[k].f1, pub[k].f2};
    std::cout << toString(pub[k].pads) << " pads (mu_s " << c.static_friction << ", " << c.speed_m_s * 3.6 << " km/h):";
    for (int o = 0; o < 4; ++o) {
      std::cout << " " << kDriveOutputNames[o] << " " << lin.rms[o] << " (" << theirs[o] << ", "
                << 100 * (lin.rms[o] / theirs[o] - 1) << " %)";
      RecordProperty(std::string(toString(pub[k].pads)) + "_" + kDriveOutputNames[o], std::to_string(lin.rms[o]));
      EXPECT_NEAR(lin.rms[o] / theirs[o], 1.0, kDocumentedGap) << kDriveOutputNames[o];
    }
    std::cout << "\n";
    EXPECT_GT(lin.rms[2], lin.rms[3]);  // wheel 1 (next to the crown) above wheel 2
    rms[k] = lin.rms;
  }
  EXPECT_LT(rms[0][0], rms[1][0]);  // traction force: elastic pads raise it
  EXPECT_LT(rms[0][1], rms[1][1]);  // motor torque: elastic pads raise it
  EXPECT_GT(rms[0][2], rms[1][2]);  // friction, wheel 1: elastic pads lower it
  EXPECT_GT(rms[0][3], rms[1][3]);  // friction, wheel 2: elastic pads lower it
}

TEST(DriveParameters, BadInputIsRejectedNamingTheField) {
  DriveParameters d = referenceDrive();
  d.guidance_stiffness_n_m = -1;
  try {
    DriveModel::reference(RailCondition::kDry, std::nullopt, &d);
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "drive.guidance_stiffness");
  }
  d = referenceDrive();
  d.coupling_damping_degree = std::nan("");
  EXPECT_THROW(d.validate(), ValidationError);
  d = referenceDrive();
  d.coupling_frequency_hz = 200.0;  // above the rigid-coupling limit
  EXPECT_THROW(DriveModel::reference(RailCondition::kDry, std::nullopt, &d), ValidationError);
}

}  // namespace
}  // namespace wheelset
