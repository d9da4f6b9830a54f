// The converter's torque harmonics in the fixed-supply forced response (issue 17,
// drive_forced_response.hpp): the motor torque C_m(Omega) [1 + a6 cos(2 pi 6 f1 t) + a12 cos(2 pi
// 12 f1 t)] in the time domain, and two more lines H_t(k f1) a_k C̄ in the linearised RMS.
//  - With the loads scaled to zero and a small a6, the time-domain amplitude of the traction
//    force and of the coupling torque at 6 f1 (a single-frequency DFT over whole periods of 6 f1
//    after the transient) equals the linearised line's.
//  - Harmonics off is bit-identical to the response without the option (and zero amplitudes give
//    the same values: the torque factor is exactly 1).
//  - The linearised RMS with harmonics is sqrt(rms_loads^2 + sum_k 1/2 |z_k|^2).
//  - The case's evaluator and the forced analysis: option harmonics on|off, f1 the fixed supply's.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <numbers>

#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/drive/torque_response.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

// On the ascending branch (half the adhesion-limit creepage): at the adhesion limit itself dF/ds = 0
// and the creep forces, so the traction force, do not respond to the torque's pulsation at all.
CaseModels ascendingCase() {
  constexpr double kHalfTheAdhesionCreepage = 0.5;
  AnalysisCase c;
  c.pads = PadPreset::kRigid;
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = kHalfTheAdhesionCreepage;
  return assembleCase(c);
}

// Products and sums of a few doubles: a few ulp.
constexpr double kRoundOffRel = 1e-12;
// f1 of the Kloss motor (p Omega_sync / 2 pi) against the supply model's nominal frequency: the
// same quantity through two routes of divisions and products.
constexpr double kSupplyRouteRel = 1e-9;

int polePairs() { return static_cast<int>(ParameterTable::reference().get("motor.pole_pairs", "1")); }

// The amplitude of a series' line at f (Hz) by a single-frequency DFT over the largest whole
// number of periods of f the series holds (its mean removed), sampled at `rate` (Hz) from t0.
double lineAmplitude(const std::vector<double>& x, double rate, double t0, double f) {
  const double periods = std::floor(x.size() / rate * f);
  const auto n = static_cast<std::size_t>(std::lround(periods / f * rate));
  double mean = 0;
  for (std::size_t k = 0; k < n; ++k) mean += x[k];
  mean /= static_cast<double>(n);
  std::complex<double> sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) / rate;
    sum += (x[k] - mean) * std::exp(std::complex<double>(0, -2 * pi * f * t));
  }
  return 2.0 * std::abs(sum) / static_cast<double>(n);
}

TEST(ForcedHarmonics, TimeDomainLineAtSixF1EqualsTheLinearisedOneWithoutLoads) {
  // The 1 %: RK4 at 2.5e-4 s (12 steps per period of 6 f1 = 337 Hz) and the small
  // amplitude's nonlinear terms are each well below it.
  constexpr double kAgreementRel = 0.01;
  constexpr double kSmallAmplitude = 0.002;  // a6: 0.2 % of the mean torque, linear range
  const CaseModels c = ascendingCase();
  const double f1 = fixedSupplyFrequency(c.model, polePairs());
  TorqueHarmonics h;
  h.order6_amplitude = kSmallAmplitude;
  h.order12_amplitude = 0;
  ForcedResponseOptions o;
  o.load_scale = 0;
  o.spectra = false;
  o.harmonics = h;
  o.supply_frequency_hz = f1;
  const ForcedResponse t = forcedResponse(c.model, c.regime, c.loads, o);
  const std::vector<TorqueHarmonicLine> lines = torqueHarmonicLines(c.model, c.regime, h, f1);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].order, 6);
  EXPECT_NEAR(lines[0].frequency_hz, 6 * f1, kRoundOffRel * f1);
  EXPECT_NEAR(lines[0].torque_amplitude_nm, kSmallAmplitude * c.regime.motor_torque_nm / c.model.gearRatio(),
              kRoundOffRel * c.regime.motor_torque_nm);
  // The record starts after the transient: its first sample is at the transient's end + one step.
  const double t0 = t.transient_s + 1.0 / t.sample_rate_hz;
  for (const int channel : {0, kCouplingTorqueChannel, kMotorTorqueChannel}) {
    const double time = lineAmplitude(t.channels[channel].series, t.sample_rate_hz, t0, 6 * f1);
    const double linear = std::abs(lines[0].response[channel]);
    std::cout << kDriveOutputNames[channel] << " at 6 f1 = " << 6 * f1 << " Hz: time " << time << ", linearised "
              << linear << " (" << 100 * (time / linear - 1) << " %)\n";
    EXPECT_GT(linear, 0.0);
    EXPECT_NEAR(time, linear, kAgreementRel * linear) << kDriveOutputNames[channel];
  }
}

TEST(ForcedHarmonics, OffIsBitIdenticalAndZeroAmplitudesChangeNothing) {
  const AdhesionLimitCase c = adhesionLimitCase();
  ForcedResponseOptions o;
  o.transient_s = 0.5;
  o.record_s = 4.0;
  const ForcedResponse off = forcedResponse(c.model, c.regime, c.loads, o);
  ForcedResponseOptions zero = o;
  zero.harmonics = TorqueHarmonics{0.0, 0.0};
  zero.supply_frequency_hz = fixedSupplyFrequency(c.model, polePairs());
  const ForcedResponse z = forcedResponse(c.model, c.regime, c.loads, zero);
  for (int k = 0; k < kDriveOutputs; ++k) {
    ASSERT_EQ(off.channels[k].series.size(), z.channels[k].series.size());
    for (std::size_t n = 0; n < off.channels[k].series.size(); ++n)
      ASSERT_EQ(off.channels[k].series[n], z.channels[k].series[n]) << kDriveOutputNames[k] << " sample " << n;
    EXPECT_EQ(off.channels[k].rms, z.channels[k].rms);
  }
  // The case's evaluator without harmonics, and the forced analysis with harmonics off, give the
  // values of the response without the option.
  AnalysisCase ac;
  ac.pads = PadPreset::kRigid;
  const std::vector<CaseOutput> outputs = {CaseOutput::kTractionForceRms, CaseOutput::kCouplingTorqueRms};
  const CaseEvaluation plain = CaseEvaluator().evaluate(ac, outputs);
  const CaseEvaluation off_eval = CaseEvaluator(false, false).evaluate(ac, outputs);
  EXPECT_EQ(plain.values, off_eval.values);
  EXPECT_FALSE(off_eval.harmonics.has_value());
  EXPECT_TRUE(off_eval.linear->harmonics.empty());
  const AnalysisReport a = runAnalysis(AnalysisKind::kForced, ac, AnalysisOptions({{"method", "linear"}}, "--"));
  const AnalysisReport b =
      runAnalysis(AnalysisKind::kForced, ac, AnalysisOptions({{"method", "linear"}, {"harmonics", "off"}}, "--"));
  EXPECT_EQ(a.summary.dump(), b.summary.dump());
  EXPECT_FALSE(a.summary.contains("harmonics"));
}

TEST(ForcedHarmonics, LinearisedRmsAddsTheHarmonicLinesIncoherently) {
  const CaseModels c = ascendingCase();
  const double f1 = fixedSupplyFrequency(c.model, polePairs());
  const TorqueHarmonics h = TorqueHarmonics::fromTable(ParameterTable::reference());
  const LinearForcedResponse loads = linearForcedResponse(c.model, c.regime, c.loads);
  LinearForcedResponse with = loads;
  const std::vector<TorqueHarmonicLine> lines = torqueHarmonicLines(c.model, c.regime, h, f1);
  addTorqueHarmonics(with, lines);
  ASSERT_EQ(with.harmonics.size(), 2u);
  EXPECT_EQ(with.harmonics[1].order, 12);
  EXPECT_NEAR(with.harmonics[1].frequency_hz, 12 * f1, kRoundOffRel * f1);
  // The load lines' table is untouched.
  EXPECT_EQ(with.frequency_hz, loads.frequency_hz);
  for (int k = 0; k < kDriveOutputs; ++k) {
    double expected = loads.rms[k] * loads.rms[k];
    for (const TorqueHarmonicLine& l : lines) expected += 0.5 * std::norm(l.response[k]);
    expected = std::sqrt(expected);
    EXPECT_NEAR(with.rms[k], expected, kRoundOffRel * expected) << kDriveOutputNames[k];
    EXPECT_EQ(with.loads_rms[k], loads.rms[k]);
    EXPECT_GT(with.rms[k], loads.rms[k]) << kDriveOutputNames[k];
  }
  // The motor-torque output carries the pulsation itself: at 6 f1, far above the drive's
  // lowest modes, its line is close to i a6 C̄ (the feed-through d_t).
  constexpr double kFeedThroughRel = 0.5;  // the rotor's response adds C_m' dOmega: same order, not more
  const double direct = c.model.gearRatio() * lines[0].torque_amplitude_nm;
  EXPECT_NEAR(std::abs(lines[0].response[kMotorTorqueChannel]), direct, kFeedThroughRel * direct);
}

TEST(ForcedHarmonics, ForcedAnalysisReportsTheLinesAndTheFixedSupply) {
  AnalysisCase ac;
  ac.pads = PadPreset::kRigid;
  const AnalysisReport r =
      runAnalysis(AnalysisKind::kForced, ac, AnalysisOptions({{"method", "linear"}, {"harmonics", "on"}}, "--"));
  const nlohmann::json& s = r.summary;
  ASSERT_TRUE(s.contains("harmonics"));
  const CaseModels m = assembleCase(ac);
  const double f1 = fixedSupplyFrequency(m.model, polePairs());
  EXPECT_NEAR(s["harmonics"]["supply_frequency_hz"].get<double>(), f1, kRoundOffRel * f1);
  // Kloss on the nominal supply: p Omega_sync / 2 pi is the supply's nominal frequency.
  const SupplyMotor supply = caseSupplyMotor(ac, m.table);
  EXPECT_NEAR(f1, supply.nominalSupplyFrequency(), kSupplyRouteRel * f1);
  const auto& lines = s["linear"]["harmonics"];
  ASSERT_EQ(lines.size(), 2u);
  for (int k = 0; k < kDriveOutputs; ++k) {
    const std::string name = kDriveOutputNames[k];
    double expected = std::pow(s["linear"]["loads_rms"][name].get<double>(), 2);
    for (const auto& l : lines) expected += 0.5 * std::pow(l["amplitude"][name].get<double>(), 2);
    EXPECT_NEAR(s["linear"]["rms"][name].get<double>(), std::sqrt(expected), kRoundOffRel * std::sqrt(expected)) << name;
  }
  // The named outputs carry the harmonics too.
  EXPECT_EQ(s["outputs"]["traction_force_rms_n"].get<double>(), s["linear"]["rms"]["traction_force"].get<double>());
  // The circuit motor: f1 is its supply frequency.
  AnalysisCase circuit = ac;
  circuit.motor = MotorModel::kCircuit;
  const AnalysisReport rc =
      runAnalysis(AnalysisKind::kForced, circuit, AnalysisOptions({{"method", "linear"}, {"harmonics", "on"}}, "--"));
  EXPECT_NEAR(rc.summary["harmonics"]["supply_frequency_hz"].get<double>(), supply.nominalSupplyFrequency(),
              kSupplyRouteRel * supply.nominalSupplyFrequency());
  // A bad value names the option.
  try {
    runAnalysis(AnalysisKind::kForced, ac, AnalysisOptions({{"method", "linear"}, {"harmonics", "yes"}}, "--"));
    FAIL() << "harmonics=yes accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "--harmonics");
  }
}

TEST(ForcedHarmonics, OptionsAreValidated) {
  ForcedResponseOptions o;
  o.harmonics = TorqueHarmonics{};
  EXPECT_THROW(o.validate(), ValidationError);  // no supply frequency
  o.supply_frequency_hz = 56.23;
  EXPECT_NO_THROW(o.validate());
  o.supply_frequency_hz = 100;  // 12 f1 = 1200 Hz: beyond the step's 1000 Hz
  EXPECT_THROW(o.validate(), ValidationError);
  o.harmonics->order12_amplitude = 0;  // 6 f1 = 600 Hz only
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace wheelset
