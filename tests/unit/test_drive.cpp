// Longitudinal drive dynamics (MODEL.md §5): stationary regimes, the exact Jacobian against
// finite differences, stability on both branches and at the adhesion limit, free motion and
// limit cycles, the energy balance, Hopf diagrams, and the forced response (time domain vs
// linearised). The comparisons with the published figures are recorded, not tuned to.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wheelset/adhesion_limit_case.hpp"
#include "wheelset/drive_free_motion.hpp"
#include "wheelset/published.hpp"
#include "wheelset/validation.hpp"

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
  EXPECT_NEAR(r.efficiency, 1 - r.creepage, 1e-15);
  const auto dy = m.derivative<double>(r.state, m.staticLoad(), m.staticLoad());
  const double scale = r.wheel_speed_rad_s * 1e3;  // rad/s^2 scale of the accelerations
  for (int k = 0; k < DriveModel::kStates; ++k) EXPECT_LT(std::abs(dy[k]), kFixedPointRelTol * scale) << "state " << k;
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
    EXPECT_NEAR(p.efficiency, 1 - p.creepage, 1e-15);
    previous = p.speed_m_s;
  }
  EXPECT_FALSE(nominalTorqueSpeed(DriveModel::reference(RailCondition::kDry, 0.2)).achievable);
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

TEST(ForcedResponse, LinearisedAndTimeDomainAgreeForSmallExcitation) {
  // Load variations scaled to 1 %: the nonlinear terms are O(1e-2) of the linear ones squared
  // away, measured 2e-5; whole periods of the lines make the RMS comparison exact otherwise.
  constexpr double kSmallExcitationRelTol = 1e-3;
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.5;
  const AdhesionLimitCase c = adhesionLimitCase(ao);
  constexpr double kScale = 0.01;
  const LinearForcedResponse lin = linearForcedResponse(c.model, c.regime, c.loads, kScale);
  ForcedResponseOptions fo;
  fo.load_scale = kScale;
  fo.transient_s = 4.0;
  fo.record_s = 4.0;
  const ForcedResponse t = forcedResponse(c.model, c.regime, c.loads, fo);
  for (int k = 0; k < kDriveOutputs; ++k)
    EXPECT_NEAR(t.channels[k].rms / lin.rms[k], 1.0, kSmallExcitationRelTol) << kDriveOutputNames[k];
}

TEST(ForcedResponse, RecordsTheAdhesionLimitRmsAgainstThePublishedValues) {
  // Published (rigid / elastic pads, damping degrees 0.1): traction force 1.337 / 1.445 kN,
  // motor torque 0.351 / 0.374 kNm, friction 0.914 + 0.800 / 0.755 + 0.634 kN. Recorded; the
  // orders of magnitude and the trends (elastic pads: more traction-force variation, wheel 1
  // above wheel 2) are asserted.
  constexpr double kOrderOfMagnitude = 2.0;
  struct Published { PadPreset pads; double t, m, f1, f2; };
  const Published pub[] = {{PadPreset::kRigid, 1337, 351, 914, 800}, {PadPreset::kElastic, 1445, 374, 755, 634}};
  double traction[2];
  for (int k = 0; k < 2; ++k) {
    AdhesionLimitOptions ao;
    ao.pads = pub[k].pads;
    const AdhesionLimitCase c = adhesionLimitCase(ao);
    const LinearForcedResponse lin = linearForcedResponse(c.model, c.regime, c.loads);
    const double ours[4] = {lin.rms[0], lin.rms[1], lin.rms[2], lin.rms[3]};
    const double theirs[4] = {pub[k].t, pub[k].m, pub[k].f1, pub[k].f2};
    std::cout << toString(pub[k].pads) << " pads (mu_s " << c.static_friction << ", " << c.speed_m_s * 3.6 << " km/h):";
    for (int o = 0; o < 4; ++o) {
      std::cout << " " << kDriveOutputNames[o] << " " << ours[o] << " (" << theirs[o] << ")";
      RecordProperty(std::string(toString(pub[k].pads)) + "_" + kDriveOutputNames[o], std::to_string(ours[o]));
      EXPECT_GT(ours[o], theirs[o] / kOrderOfMagnitude);
      EXPECT_LT(ours[o], theirs[o] * kOrderOfMagnitude);
    }
    std::cout << "\n";
    EXPECT_GT(ours[2], ours[3]);
    traction[k] = ours[0];
  }
  EXPECT_LT(traction[0], traction[1]);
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
