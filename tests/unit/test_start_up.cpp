// Start-up of the converter-fed drive (MODEL.md §5b, start_up.hpp): on a high-adhesion rail the
// speed history is the quasi-static train equation (integrated here, independently of the
// solver), the energy integrals balance and the kinetic energy is the work of the guidance force,
// the harmonic response in the time domain is the linearised one (campbell.hpp) at small
// amplitude, and on a wet rail the run without anti-slip ends in wheel-spin while anti-slip
// reaches the target; bad options name their field, and a cancelled token stops the run.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "converter_case.hpp"
#include "rejected_field.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/drive/start_up.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

constexpr double kGravity_m_s2 = 9.80665;  // start_up.cpp's g (standard gravity)

using CaseDrive = ConverterCase;

AnalysisCase dryCase() { return dryConverterCase(); }
AnalysisCase wetCase(double mu_s = 0.30) { return wetConverterCase(mu_s); }

StartUpOptions quietOptions() {
  StartUpOptions o;
  o.rough_rails = false;
  o.harmonics = false;
  o.anti_slip = false;
  return o;
}

// ---------------------------------------------------------------------------------------------
// (a) The speed history against the quasi-static train equation
//   m_eff dV/dt = C_d(V) ramp(t) / R - (A + B V + C V^2) / n_d - m_eq g sin(gamma),
//   m_eff = m_eq + (i^2 J_m + J_wheelset) / R^2,
// the rotating inertias brought to the rim with ideal rolling (the creepage, a few per mille on a
// dry rail, changes the rotating speeds by that fraction), J_wheelset = 1 / Phi_0^2 the whole
// wheelset's rotary inertia (i^2 J_p at the crown included) from the unit-modal-inertia rigid mode.

struct QuasiStatic {
  const TractionCharacteristic& demand;
  const TrainParameters& train;
  double ramp_s, radius_m, m_eff_kg;
  double acceleration(double t, double v) const {
    const double ramp = ramp_s > 0 ? std::min(1.0, t / ramp_s) : 1.0;
    const double m_eq = train.equivalentMass();
    return (demand.demand(v) * ramp / radius_m - train.resistance(v) / train.driven_wheelsets -
            m_eq * kGravity_m_s2 * std::sin(std::atan(train.gradient))) /
           m_eff_kg;
  }
  // One RK4 step of size h from (t, v).
  double step(double t, double v, double h) const {
    const double k1 = acceleration(t, v), k2 = acceleration(t + h / 2, v + h / 2 * k1),
                 k3 = acceleration(t + h / 2, v + h / 2 * k2), k4 = acceleration(t + h, v + h * k3);
    return v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
};

struct QuasiStaticComparison {
  double max_deviation_m_s = 0;  // largest |V_sim - V_qs| over the recorded history
  double final_speed_m_s = 0;
  double duration_s = 0;
  StartUpResult result;
};

QuasiStaticComparison compareWithQuasiStatic(const CaseDrive& s, const TractionCharacteristic& demand,
                                             const TrainParameters& train, const ControlParameters& control,
                                             const StartUpOptions& o) {
  QuasiStaticComparison c;
  c.result = startUp(s.base, s.motor, demand, control, s.harmonics(), train, s.loads(), o);
  const double i = s.base.gearRatio(), radius = s.base.wheelRadius();
  const double phi0 = s.base.modeAtWheel(0, 0);
  const double j_wheelset = 1.0 / (phi0 * phi0);
  const double m_eff =
      train.equivalentMass() + (i * i * s.base.drive().rotor_inertia_kgm2 + j_wheelset) / (radius * radius);
  const QuasiStatic qs{demand, train, control.torque_ramp_time_s, radius, m_eff};
  // Two RK4 steps per recorded sample (2 ms apart: 1 ms steps). The ODE is smooth but for the
  // ramp's end and the characteristic's corner; its RK4 error is far below any tolerance here.
  constexpr int kStepsPerSample = 2;
  const auto& h = c.result.history;
  double v = o.start_speed_m_s;
  for (std::size_t k = 0; k < h.time_s.size(); ++k) {
    if (k > 0) {
      const double dt = (h.time_s[k] - h.time_s[k - 1]) / kStepsPerSample;
      for (int m = 0; m < kStepsPerSample; ++m) v = qs.step(h.time_s[k - 1] + m * dt, v, dt);
    }
    c.max_deviation_m_s = std::max(c.max_deviation_m_s, std::abs(h.speed_m_s[k] - v));
  }
  c.final_speed_m_s = h.speed_m_s.back();
  c.duration_s = h.time_s.back();
  return c;
}

TEST(StartUp, OnAHighAdhesionRailTheSpeedIsTheQuasiStaticTrainEquation) {
  const CaseDrive s(dryCase());
  const TractionCharacteristic demand = s.demand(1.4);  // constant torque to 51 km/h, constant power above
  ControlParameters control = s.control();
  control.speed_filter_time_constant_s = 1e-3;  // see below: the filter's lag is the quasi-static's error
  StartUpOptions o = quietOptions();
  o.target_speed_m_s = 80.0 / 3.6;
  const QuasiStaticComparison c = compareWithQuasiStatic(s, demand, s.train(), control, o);
  ASSERT_TRUE(c.result.outputs.target_reached) << c.result.method;
  // Differences from the quasi-static equation: (1) the rotor-speed filter's lag tau_f dOmega/dt
  // lowers the slip frequency by p tau_f i V' / (2 pi R) ~ 1e-3 Hz of ~0.6..0.9 Hz (tau_f = 1 ms):
  // 1.2e-3 of the torque (measured; at the set's tau_f = 10 ms it is 1.2 %, hence 1 ms here);
  // (2) the creepage (< 1 %) in the rotating inertias' share (2 % of m_eff); (3) the ramp's
  // transient (torsion and rebound, damped within a second). Over the 18 m/s gained that is at
  // most ~3e-2 m/s; observed (see the log) 0.019 m/s. Leaving the rotating inertias out of m_eff
  // (2 %) would be off by 0.36 m/s.
  constexpr double kQuasiStaticSpeedTol_m_s = 0.05;
  EXPECT_LT(c.max_deviation_m_s, kQuasiStaticSpeedTol_m_s);
  // The corner of the characteristic is passed: the run goes beyond V_b / r.
  EXPECT_GT(c.final_speed_m_s, demand.base_speed_m_s / demand.demand_ratio);
  std::printf("[ figures  ] level: %.2f s to %.1f km/h, max |V - V_quasi-static| %.4f m/s\n", c.duration_s,
              c.final_speed_m_s * 3.6, c.max_deviation_m_s);

  // Up a 10 per mille gradient (train.gradient through the parameter table).
  const TrainParameters uphill = TrainParameters::fromTable(s.t.with("train.gradient", 0.01));
  ASSERT_NEAR(uphill.gradient, 0.01, 0.0);
  StartUpOptions short_run = o;
  short_run.target_speed_m_s = 40.0 / 3.6;
  const QuasiStaticComparison g = compareWithQuasiStatic(s, demand, uphill, control, short_run);
  ASSERT_TRUE(g.result.outputs.target_reached);
  EXPECT_LT(g.max_deviation_m_s, kQuasiStaticSpeedTol_m_s);
  // The gradient is felt: m_eq g sin(gamma) = 11.8 kN per wheelset against the 66 kN tractive
  // effort, so the same run on the level is ~20 % shorter.
  const QuasiStaticComparison level = compareWithQuasiStatic(s, demand, s.train(), control, short_run);
  constexpr double kGradientSlowdown = 1.1;  // half the expected ~20 %: a trend, not a figure
  EXPECT_GT(g.duration_s, kGradientSlowdown * level.duration_s);
  std::printf("[ figures  ] 10 per mille: %.2f s to 40 km/h (level %.2f s), max |V - V_qs| %.4f m/s\n", g.duration_s,
              level.duration_s, g.max_deviation_m_s);
}

// ---------------------------------------------------------------------------------------------
// (b) Energy: the solver's own balance of its energy integrals, and independently the kinetic
// energy of the train against the work of the forces on it, from the recorded history.

// Trapezoidal integral of y(t) over the recorded samples.
template <class F>
double trapezoid(const StartUpHistory& h, F&& y) {
  double sum = 0;
  for (std::size_t k = 1; k < h.time_s.size(); ++k) sum += 0.5 * (y(k - 1) + y(k)) * (h.time_s[k] - h.time_s[k - 1]);
  return sum;
}

TEST(StartUp, TheEnergyBalancesWithRoughRailsHarmonicsAndAntiSlip) {
  const CaseDrive s(wetCase());
  const TractionCharacteristic demand = s.demand(1.4);  // above the wet rail's adhesion: anti-slip acts
  const TrainParameters train = s.train();
  StartUpOptions o;  // rough rails, harmonics, anti-slip: all on
  o.target_speed_m_s = 30.0 / 3.6;
  o.output_rate_hz = 2000;  // the trapezoid below sees the guidance force's modes (~20 Hz) finely
  const StartUpResult r = startUp(s.base, s.motor, demand, s.control(), s.harmonics(), train, s.loads(), o);
  ASSERT_TRUE(r.outputs.target_reached) << r.method;
  ASSERT_GT(r.outputs.anti_slip_interventions, 0);
  // The energy integrals are states of the same RK4 as the motion: their balance with the
  // mechanical energy is off by the method's truncation error only (~1e-10 of the motor's work
  // observed at h = 2.5e-4 s); a sign or factor error in any term would be > 1e-3.
  constexpr double kEnergyResidualTol = 1e-8;
  EXPECT_LT(r.outputs.energy_balance_residual, kEnergyResidualTol);
  EXPECT_GT(r.outputs.energy_balance_residual, 0.0);  // computed, not a default

  // The train's share m_t = m_eq - m_w is pulled by the guidance force alone (level track):
  //   m_t (V_end^2 - V_0^2) / 2 = integral of (T - (A + B V + C V^2) / n_d) V dt.
  const auto& h = r.history;
  const double n_d = train.driven_wheelsets, m_eq = train.equivalentMass();
  const double m_t = m_eq - s.base.drive().wheelset_mass_kg;
  const double v0 = h.speed_m_s.front(), v1 = h.speed_m_s.back();
  const double work_t = trapezoid(h, [&](std::size_t k) {
    return (h.traction_force_n[k] - train.resistance(h.speed_m_s[k]) / n_d) * h.speed_m_s[k];
  });
  const double kinetic_t = 0.5 * m_t * (v1 * v1 - v0 * v0);
  // The trapezoid at 2 kHz on a smooth force (the guidance filters the loads above its ~20 Hz
  // mode): its error ~(2 pi f dt)^2 / 12 ~ 3e-5 of the oscillating part, itself ~1 % of the force.
  constexpr double kKineticEnergyRelTol = 1e-5;
  EXPECT_NEAR(work_t / kinetic_t, 1.0, kKineticEnergyRelTol);
  // The whole equivalent mass m_eq against the creep forces' work: they also pull the wheelset
  // (its rebound's kinetic energy, a few J, is the difference) — coarser, since the creep forces
  // carry the rough rails' load lines up to 1 kHz, at this sampling's Nyquist frequency.
  constexpr double kCreepWorkRelTol = 1e-4;
  const double work_f = trapezoid(h, [&](std::size_t k) {
    return (h.friction1_n[k] + h.friction2_n[k] - train.resistance(h.speed_m_s[k]) / n_d) * h.speed_m_s[k];
  });
  const double kinetic = 0.5 * m_eq * (v1 * v1 - v0 * v0);
  EXPECT_NEAR(work_f / kinetic, 1.0, kCreepWorkRelTol);
  std::printf("[ figures  ] energy residual %.3g; guidance work / (m_t dV^2/2) - 1 = %.3g; "
              "creep work / (m_eq dV^2/2) - 1 = %.3g\n",
              r.outputs.energy_balance_residual, work_t / kinetic_t - 1.0, work_f / kinetic - 1.0);
}

// ---------------------------------------------------------------------------------------------
// (c) The response to the converter's 6 f1 harmonic, time domain against the linearisation.

// Amplitude of y at frequency f in the samples [a, a + n) (sample interval dt): a single-frequency
// DFT after removing the least-squares line (the mean force is ~1e4 times the amplitude and would
// leak through the window's edges otherwise).
double amplitudeAt(const std::vector<double>& y, std::size_t a, std::size_t n, double dt, double f_hz) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k);
    sx += x;
    sy += y[a + k];
    sxx += x * x;
    sxy += x * y[a + k];
  }
  const double nn = static_cast<double>(n);
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx), offset = (sy - slope * sx) / nn;
  std::complex<double> sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = y[a + k] - (offset + slope * static_cast<double>(k));
    sum += r * std::polar(1.0, -2 * pi * f_hz * dt * static_cast<double>(k));
  }
  return 2.0 * std::abs(sum) / nn;
}

TEST(StartUp, TheHarmonicResponseAtSmallAmplitudeIsTheLinearisedOne) {
  const CaseDrive s(wetCase());
  const TractionCharacteristic demand = s.demand(1.0);
  TrainParameters train = s.train();
  train.trailing_mass_kg = 1e12;  // the speed stays put: the linearisation's fixed running speed
  ControlParameters control = s.control();
  control.torque_ramp_time_s = 0.0;
  // The linearisation holds the supply fixed; the controller reads a filtered rotor speed. A slow
  // filter (tau_f = 2 s) passes 1 / (2 pi 6 f1 tau_f) ~ 3e-3 of the rotor's 6 f1 pulsation to the
  // supply, so the controller does not respond at 6 f1. The mean supply settles more slowly than
  // tau_f: the rotor follows part of the supply's change (the wet rail's creep slope is soft
  // against the motor's), so the loop's time constant is tau_f / (1 - g), ~3.6 s observed.
  control.speed_filter_time_constant_s = 2.0;
  const TorqueHarmonics harmonics{1e-3, 0.0};  // a6 small: the response is linear; no 12 f1
  StartUpOptions o = quietOptions();
  o.harmonics = true;
  o.start_speed_m_s = 5.0 / 3.6;  // low speed: 6 f1 ~ 28 Hz near the rotor-shaft and rebound modes
  o.target_speed_m_s = 6.0 / 3.6;
  // 40 s to settle (11 loop time constants: the supply within ~1e-5 Hz of the regime's) + 4 s.
  constexpr double kSettle_s = 40.0;
  o.max_duration_s = kSettle_s + 4.0;
  o.output_rate_hz = 2000;
  const StartUpResult r = startUp(s.base, s.motor, demand, control, harmonics, train, LoadLinesAtSpeed{}, o);
  ASSERT_FALSE(r.outputs.target_reached);
  ASSERT_FALSE(r.outputs.wheel_spin);
  const auto& h = r.history;
  // The speed held: (T - resistance) / m_t with m_t ~ 1.7e11 kg changes V by ~1e-5 m/s in 44 s.
  constexpr double kHeldSpeedRelTol = 1e-4;
  EXPECT_NEAR(h.speed_m_s.back() / o.start_speed_m_s, 1.0, kHeldSpeedRelTol);
  const double dt = h.time_s[1] - h.time_s[0];
  const std::size_t from = static_cast<std::size_t>(std::lround(kSettle_s / dt));
  ASSERT_LT(from, h.time_s.size());
  double f1 = 0, v = 0;
  for (std::size_t k = from; k < h.time_s.size(); ++k) {
    f1 += h.supply_frequency_hz[k];
    v += h.speed_m_s[k];
  }
  f1 /= static_cast<double>(h.time_s.size() - from);
  v /= static_cast<double>(h.time_s.size() - from);
  const double f6 = 6.0 * f1;
  // Whole periods of 6 f1 within the recorded window after the transient.
  const double periods = std::floor((h.time_s.back() - h.time_s[from]) * f6);
  const std::size_t n = static_cast<std::size_t>(std::lround(periods / (f6 * dt)));
  const double traction = amplitudeAt(h.traction_force_n, from, n, dt, f6);
  const double coupling = amplitudeAt(h.coupling_torque_wheelset_nm, from, n, dt, f6);

  const CampbellPoint p = campbellPoint(s.base, s.motor, demand, harmonics, v, 0.02);
  ASSERT_FALSE(p.adhesion_limited);
  // The controller settled on the regime's supply: the initial offset p i V s0 / (2 pi R) ~ 0.16 Hz
  // decayed by exp(-11).
  constexpr double kSettledSupplyTol_hz = 1e-4;
  EXPECT_NEAR(p.supply_frequency_hz, f1, kSettledSupplyTol_hz);
  // Linear against nonlinear at a6 = 1e-3: the nonlinearity is O(a6) of the response; the slow
  // filter's pass-through ~3e-3; the window's leakage (whole periods to half a sample) ~1e-4.
  constexpr double kLinearVsTimeRelTol = 0.01;
  EXPECT_NEAR(traction / p.harmonic[0].traction_amplitude_n, 1.0, kLinearVsTimeRelTol);
  EXPECT_NEAR(coupling / p.harmonic[0].coupling_amplitude_nm, 1.0, kLinearVsTimeRelTol);
  // Not a tiny response: well above the numerical noise of the time domain.
  EXPECT_GT(p.harmonic[0].traction_amplitude_n, 1.0);
  std::printf("[ figures  ] 6 f1 = %.3f Hz at %.2f km/h: traction %.4f N (linear %.4f, ratio %.5f), "
              "coupling %.4f N m (linear %.4f, ratio %.5f)\n",
              f6, v * 3.6, traction, p.harmonic[0].traction_amplitude_n, traction / p.harmonic[0].traction_amplitude_n,
              coupling, p.harmonic[0].coupling_amplitude_nm, coupling / p.harmonic[0].coupling_amplitude_nm);
}

// ---------------------------------------------------------------------------------------------
// (d) Events on a wet rail, bad options, cancellation.

std::size_t firstEvent(const StartUpResult& r, const std::string& kind) {
  for (std::size_t k = 0; k < r.events.size(); ++k)
    if (r.events[k].kind == kind) return k;
  return r.events.size();
}

TEST(StartUp, OnAWetRailWithoutAntiSlipTheWheelsSpinAndWithItTheTargetIsReached) {
  const CaseDrive s(wetCase(0.30));
  const TractionCharacteristic demand = s.demand(1.4);  // above the wet rail's adhesion limit
  const LoadLinesAtSpeed loads = s.loads();
  StartUpOptions o;  // rough rails and harmonics on
  o.anti_slip = false;
  const StartUpResult spin = startUp(s.base, s.motor, demand, s.control(), s.harmonics(), s.train(), loads, o);
  EXPECT_TRUE(spin.outputs.wheel_spin);
  EXPECT_FALSE(spin.outputs.target_reached);
  EXPECT_TRUE(std::isnan(spin.outputs.time_to_target_s));
  ASSERT_FALSE(spin.events.empty());
  EXPECT_EQ(spin.events.back().kind, "wheel-spin");
  const std::size_t descending = firstEvent(spin, "descending-branch");
  EXPECT_LT(descending + 1, spin.events.size()) << "a descending-branch event before the spin";
  EXPECT_GT(spin.outputs.descending_branch_time_s, 0.0);
  EXPECT_GT(spin.outputs.creepage_peak, o.wheel_spin_creepage);
  EXPECT_EQ(spin.outputs.anti_slip_interventions, 0);

  o.anti_slip = true;
  const StartUpResult held = startUp(s.base, s.motor, demand, s.control(), s.harmonics(), s.train(), loads, o);
  EXPECT_TRUE(held.outputs.target_reached);
  EXPECT_FALSE(held.outputs.wheel_spin);
  EXPECT_GE(held.outputs.final_speed_m_s, 70.0 / 3.6);
  EXPECT_EQ(held.events.back().kind, "target-reached");
  EXPECT_GT(held.outputs.anti_slip_interventions, 0);
  EXPECT_LT(firstEvent(held, "anti-slip"), held.events.size());
  EXPECT_LT(held.outputs.min_torque_factor, 1.0);
  EXPECT_GE(held.outputs.min_torque_factor, s.control().anti_slip_min_factor);
  EXPECT_LT(held.outputs.creepage_peak, o.wheel_spin_creepage);
  std::printf("[ figures  ] wet 0.30, demand 1.4: without anti-slip spin at %.2f s (%.1f km/h); "
              "with it %.1f km/h in %.2f s, %d interventions, k_min %.3f\n",
              spin.outputs.duration_s, spin.outputs.final_speed_m_s * 3.6, held.outputs.final_speed_m_s * 3.6,
              held.outputs.duration_s, held.outputs.anti_slip_interventions, held.outputs.min_torque_factor);
}

TEST(StartUp, AControlThatLetsTheWheelSlipFarGivesStickSlipBurstsOnTheDescendingBranch) {
  // Dry rail at mu_s 0.25 (the adhesion limit at a creepage of about 0.03), 1.4 C_n: with the
  // anti-slip threshold at 0.15 and no rate threshold the wheel slips deep into the descending
  // branch before the control cuts the torque, and each re-adhesion rings the traction force; with
  // the set's 0.06 the control holds it near the limit and no burst passes the threshold.
  AnalysisCase c = dryCase();
  c.static_friction = 0.25;
  const CaseDrive s(c);
  StartUpOptions o;
  o.rough_rails = false;  // the bursts are the drive's, not the rails'
  o.target_speed_m_s = 8.0;
  ControlParameters loose = s.control();
  loose.anti_slip_creepage = 0.15;
  loose.anti_slip_creepage_rate_per_s = 100;
  const StartUpResult r = startUp(s.base, s.motor, s.demand(1.4), loose, s.harmonics(), s.train(), {}, o);
  ASSERT_TRUE(r.outputs.target_reached);
  EXPECT_GT(r.outputs.stick_slip_bursts, 0);
  const double threshold = 0.1 * s.demand(1.0).nominal_wheelset_torque_nm / s.base.wheelRadius();
  EXPECT_GT(r.outputs.stick_slip_peak_amplitude_n, threshold);
  EXPECT_GT(r.outputs.descending_branch_time_s, 0.0);
  for (const StartUpEvent& e : r.events)
    if (e.kind == "stick-slip") {
      EXPECT_GT(e.amplitude_n, threshold) << e.time_s;
      EXPECT_GT(e.duration_s, 0.0) << e.time_s;
      EXPECT_GT(e.frequency_hz, 0.0) << e.time_s;
    }
  const StartUpResult held = startUp(s.base, s.motor, s.demand(1.4), s.control(), s.harmonics(), s.train(), {}, o);
  EXPECT_EQ(held.outputs.stick_slip_bursts, 0);
  EXPECT_LT(held.outputs.creepage_peak, r.outputs.creepage_peak);
}

TEST(StartUp, BadOptionsNameTheirField) {
  const CaseDrive s(dryCase());
  const auto run = [&](const StartUpOptions& o) {
    return rejectedField([&] {
      startUp(s.base, s.motor, s.demand(1.0), s.control(), s.harmonics(), s.train(), LoadLinesAtSpeed{}, o);
    });
  };
  StartUpOptions o = quietOptions();
  o.start_speed_m_s = 0.9;  // below DriveParameters::kMinRunningSpeed_m_s = 1 m/s
  EXPECT_EQ(run(o), "start_speed");
  o = quietOptions();
  o.target_speed_m_s = o.start_speed_m_s;
  EXPECT_EQ(run(o), "target_speed");
  o.target_speed_m_s = 0.5 * o.start_speed_m_s;
  EXPECT_EQ(run(o), "target_speed");
  o = quietOptions();
  o.time_step_s = 2.6e-4;
  EXPECT_EQ(run(o), "time_step");
  o = quietOptions();
  o.max_duration_s = 0;
  EXPECT_EQ(run(o), "max_duration");
  // The train's parameters too.
  TrainParameters train = s.train();
  train.gradient = 0.2;
  EXPECT_EQ(rejectedField([&] {
              startUp(s.base, s.motor, s.demand(1.0), s.control(), s.harmonics(), train, LoadLinesAtSpeed{}, quietOptions());
            }),
            "train.gradient");
  // A valid run with the same helper names nothing (the helper can tell a pass).
  StartUpOptions ok = quietOptions();
  ok.max_duration_s = 0.01;
  EXPECT_EQ(run(ok), "");
}

TEST(StartUp, ACancelledTokenStopsTheRun) {
  const CaseDrive s(dryCase());
  StartUpOptions o = quietOptions();
  o.max_duration_s = 600;  // far longer than the probe lets it run
  std::atomic<int> calls{0};
  constexpr int kCancelAtCall = 3;
  const CancellationToken token;
  token.setProbe([&] { return ++calls >= kCancelAtCall; }, "the test's probe");
  const CancellationScope scope(&token);
  try {
    startUp(s.base, s.motor, s.demand(1.0), s.control(), s.harmonics(), s.train(), LoadLinesAtSpeed{}, o);
    FAIL() << "no CancelledError";
  } catch (const CancelledError& e) {
    EXPECT_EQ(e.cause(), CancelCause::kRequested);
  }
  // Stopped at the probe's call, not after the run: one check per kCancellationStride steps.
  EXPECT_EQ(calls.load(), kCancelAtCall);
}

}  // namespace
}  // namespace wheelset
