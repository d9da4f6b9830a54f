// Identification from measurement files (optimiser/identification.hpp): parameters recovered
// from synthetic measurements made by the model with seeded noise (inside about two reported
// standard deviations, several seeds, magnitude only and with phase), a parameter the data
// cannot see reported not identifiable, natural frequencies and axle-box RMS, identical results
// on 1 and 2 threads, the fitted parameter file, and strict rejection of bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>

#include "gaussian_noise.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/optimiser/identification.hpp"
#include "wheelset/parameters/parameter_writer.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

// The acceptance criterion, "inside about two reported standard deviations". The seeds are fixed,
// so the test is deterministic (largest deviation measured: 1.85 std, loss factor with phase).
constexpr double kCoverageSigmas = 2.0;
// The reported std must also be informative: below 10 % of the value for these data (30 points
// at 3 % noise determine the pad stiffness and loss factor to ~1-3 %).
constexpr double kMaxRelativeStd = 0.1;
// Noise-free data are fitted to the solver's convergence, far below any measurement error.
constexpr double kNoiseFreeRelTol = 1e-5;
constexpr double kMeasurementSigmaRel = 0.03;  // 3 %: a good hammer test
const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 4};

const std::string kPad = "track.pad_stiffness_elastic";
const std::string kEta = "track.pad_loss_factor_elastic";
constexpr double kTruePad = 180e6;  // the reference 140e6 is the start
constexpr double kTrueEta = 0.35;   // the reference 0.25 is the start

AnalysisCase elasticCase() {
  AnalysisCase c;
  c.pads = PadPreset::kElastic;
  return c;
}

// A frequency-response file: its header and rows, values in full precision.
std::string frfCsv(const std::string& magnitude_column, const std::vector<double>& f, const std::vector<Complex>& h,
                   bool phase, double sigma_rel, Gaussian* noise) {
  std::ostringstream s;
  s << "# synthetic: the model with seeded noise\nfrequency_hz," << magnitude_column << (phase ? ",phase_rad" : "")
    << ",sigma_rel\n";
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double mag = std::abs(h[i]) * std::exp(noise ? sigma_rel * (*noise)() : 0.0);
    s << formatValue(f[i]) << ',' << formatValue(mag);
    if (phase) s << ',' << formatValue(std::arg(h[i]) + (noise ? sigma_rel * (*noise)() : 0.0));
    s << ',' << formatValue(sigma_rel) << '\n';
  }
  return s.str();
}

// Synthetic measurement of `kind` at the case `truth`, log-spaced frequencies.
Measurement synthetic(const std::string& kind, const std::string& magnitude_column, const AnalysisCase& truth,
                      double f_lo, double f_hi, int n, bool phase, std::optional<std::uint64_t> seed) {
  std::vector<double> f;
  for (int i = 0; i < n; ++i) f.push_back(f_lo * std::pow(f_hi / f_lo, i / (n - 1.0)));
  const Measurement shape = parseMeasurement(frfCsv(magnitude_column, f, std::vector<Complex>(f.size(), 1.0), false,
                                                    kMeasurementSigmaRel, nullptr),
                                             kind, "shape.csv");
  const std::vector<Complex> h = predict(truth, shape);
  Gaussian noise(seed.value_or(0));
  return parseMeasurement(frfCsv(magnitude_column, f, h, phase, kMeasurementSigmaRel, seed ? &noise : nullptr), kind,
                          "synthetic_" + kind + ".csv");
}

AnalysisCase truthCase() {
  AnalysisCase t = elasticCase();
  t.set(kPad, kTruePad);
  t.set(kEta, kTrueEta);
  return t;
}

const IdentifiedParameter& param(const IdentificationResult& r, const std::string& name) {
  for (const auto& p : r.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

void expectCovers(const IdentifiedParameter& p, double truth) {
  EXPECT_TRUE(p.identifiable) << p.name;
  EXPECT_LT(p.std_dev, kMaxRelativeStd * p.value) << p.name;
  EXPECT_LE(std::abs(p.value - truth), kCoverageSigmas * p.std_dev)
      << p.name << " = " << p.value << " +- " << p.std_dev << ", truth " << truth;
}

void recoverPadFromMobility(bool phase) {
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Measurement m = synthetic("rail-elastic", "mobility_m_per_n_s", truthCase(), 20, 600, 30, phase, seed);
    IdentificationOptions o;
    o.threads = 2;
    const IdentificationResult r = identify(elasticCase(), {m}, {{kPad, {}, {}, {}}, {kEta, {}, {}, {}}}, o);
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
    expectCovers(param(r, kPad), kTruePad);
    expectCovers(param(r, kEta), kTrueEta);
    EXPECT_EQ(r.residuals.size(), m.residualCount());
    EXPECT_LT(r.cost, r.initial_cost);
  }
}

TEST(Identification, RailMobilityMagnitudeOnlyRecoversPadStiffnessAndLossFactor) { recoverPadFromMobility(false); }

TEST(Identification, RailMobilityWithPhaseRecoversPadStiffnessAndLossFactor) { recoverPadFromMobility(true); }

TEST(Identification, NoiseFreeReceptanceIsFittedExactlyWithAndWithoutPhase) {
  const Measurement mag = synthetic("rail-elastic", "receptance_m_per_n", truthCase(), 20, 600, 30, false, std::nullopt);
  const Measurement both = synthetic("rail-elastic", "receptance_m_per_n", truthCase(), 20, 600, 30, true, std::nullopt);
  const std::vector<FreeParameter> free = {{kPad, {}, {}, {}}, {kEta, {}, {}, {}}};
  const IdentificationResult a = identify(elasticCase(), {mag}, free, {});
  const IdentificationResult b = identify(elasticCase(), {both}, free, {});
  for (const IdentificationResult* r : {&a, &b}) {
    ASSERT_EQ(r->status, FitStatus::kConverged) << r->message;
    EXPECT_NEAR(param(*r, kPad).value, kTruePad, kNoiseFreeRelTol * kTruePad);
    EXPECT_NEAR(param(*r, kEta).value, kTrueEta, kNoiseFreeRelTol * kTrueEta);
  }
}

TEST(Identification, ParameterTheDataCannotSeeIsNotIdentifiable) {
  // An elastic-pad mobility does not depend on the rigid preset's pad stiffness.
  const Measurement m = synthetic("rail-elastic", "mobility_m_per_n_s", truthCase(), 20, 600, 30, false, 7);
  const IdentificationResult r =
      identify(elasticCase(), {m}, {{kPad, {}, {}, {}}, {"track.pad_stiffness_rigid", {}, {}, {}}, {kEta, {}, {}, {}}}, {});
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
  const IdentifiedParameter& hidden = param(r, "track.pad_stiffness_rigid");
  EXPECT_FALSE(hidden.identifiable);
  EXPECT_TRUE(std::isnan(hidden.std_dev));
  EXPECT_TRUE(param(r, kPad).identifiable);
  EXPECT_TRUE(param(r, kEta).identifiable);
  // The fitted file marks the identified keys only and keeps the hidden one at its start.
  EXPECT_EQ(r.fitted_sources.count(kPad), 1u);
  EXPECT_EQ(r.fitted_sources.count("track.pad_stiffness_rigid"), 0u);
  EXPECT_EQ(r.fitted_table.entry("track.pad_stiffness_rigid").value,
            ParameterTable::reference().entry("track.pad_stiffness_rigid").value);
}

TEST(Identification, ResultsAreIdenticalOnOneAndTwoThreads) {
  const Measurement m = synthetic("rail-elastic", "accelerance_m_per_n_s2", truthCase(), 20, 600, 30, true, 3);
  IdentificationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const std::vector<FreeParameter> free = {{kPad, {}, {}, {}}, {kEta, {}, {}, {}}};
  const IdentificationResult a = identify(elasticCase(), {m}, free, one);
  const IdentificationResult b = identify(elasticCase(), {m}, free, two);
  ASSERT_EQ(a.parameters.size(), b.parameters.size());
  for (std::size_t i = 0; i < a.parameters.size(); ++i) {
    EXPECT_EQ(a.parameters[i].value, b.parameters[i].value);
    EXPECT_EQ(a.parameters[i].std_dev, b.parameters[i].std_dev);
  }
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(Identification, BendingFrequenciesGiveTheBendingDiameter) {
  // Noise-free natural frequencies of a wheelset with a stiffer bending section.
  AnalysisCase truth;
  truth.set("axle.bending_diameter", 0.235);
  Measurement shape = parseMeasurement("quantity,value_hz,sigma_hz\nbending_1,1,0.5\nbending_2,1,0.5\n", "frequencies", "f.csv");
  const std::vector<Complex> f = predict(truth, shape);
  std::ostringstream csv;
  csv << "# bending frequencies\nquantity,value_hz,sigma_hz\nbending_1," << formatValue(f[0].real()) << ",0.5\nbending_2,"
      << formatValue(f[1].real()) << ",0.5\n";
  const Measurement m = parseMeasurement(csv.str(), "frequencies", "bending.csv");
  EXPECT_EQ(m.description, "bending frequencies");
  const IdentificationResult r = identify(AnalysisCase{}, {m}, {{"axle.bending_diameter", {}, {}, {}}}, {});
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
  EXPECT_NEAR(param(r, "axle.bending_diameter").value, 0.235, kNoiseFreeRelTol * 0.235);
  ASSERT_EQ(r.residuals.size(), 2u);
  EXPECT_EQ(r.residuals[0].quantity, "bending_1");
}

TEST(Identification, AxleBoxRmsGivesTheRoughnessOffset) {
  // The axle-box RMS scales with 10^(offset/20): two noise-free wheels at 66 km/h.
  constexpr double kSpeed = 66 / 3.6;
  constexpr double kTrueOffset = 3.0;  // dB
  // The offset is linear (dB) and fitted to the solver's convergence; 1e-4 dB is far below any
  // measurement's resolution.
  constexpr double kOffsetTolDb = 1e-4;
  AnalysisCase base;
  base.line_spacing_hz = 1.0;  // coarse lines keep the test fast; the fit does not depend on them
  AnalysisCase truth = base;
  truth.roughness_level_offset_db = kTrueOffset;
  const std::string header = "speed_m_s,wheel,acceleration_rms_m_s2,sigma_rel\n";
  const Measurement shape = parseMeasurement(header + formatValue(kSpeed) + ",1,1,0.1\n" + formatValue(kSpeed) + ",2,1,0.1\n",
                                             "axle-box", "a.csv");
  const std::vector<Complex> a = predict(truth, shape);
  const Measurement m = parseMeasurement(header + formatValue(kSpeed) + ",1," + formatValue(a[0].real()) + ",0.1\n" +
                                             formatValue(kSpeed) + ",2," + formatValue(a[1].real()) + ",0.1\n",
                                         "axle-box", "axle_box.csv");
  const IdentificationResult r = identify(base, {m}, {{"roughness_level_offset_db", {}, {}, {}}}, {});
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
  EXPECT_NEAR(param(r, "roughness_level_offset_db").value, kTrueOffset, kOffsetTolDb);
  EXPECT_EQ(r.fitted_case.roughness_level_offset_db, param(r, "roughness_level_offset_db").value);
}

TEST(Identification, CaseOutputsGiveTheRoughnessOffsetAndGuidanceDamping) {
  // Noise-free forced-response RMS at the adhesion-limit reference case, both pad presets: the
  // offset scales every output alike (10^(offset/20)), the guidance damping shapes the traction
  // force and motor torque near the rebound frequency, so both are determined.
  constexpr double kTrueOffset = -2.5;        // dB
  constexpr double kTrueGuidanceDamping = 0.2;  // the reference 0.1 is the start
  // Noise-free data are fitted to the solver's convergence: 1e-4 dB and 1e-4 relative are far
  // below any measurement's resolution.
  constexpr double kOffsetTolDb = 1e-4;
  constexpr double kDampingRelTol = 1e-4;
  AnalysisCase base;
  base.line_spacing_hz = 1.0;  // coarse lines keep the test fast; the fit does not depend on them
  AnalysisCase truth = base;
  truth.roughness_level_offset_db = kTrueOffset;
  truth.guidance_damping_degree = kTrueGuidanceDamping;
  const std::vector<std::string> outputs = {"traction_force_rms_n", "motor_torque_rms_nm", "friction_wheel1_rms_n"};
  std::string shape_csv = "output,pads,value\n";
  for (const char* pads : {"rigid", "elastic"})
    for (const std::string& o : outputs) shape_csv += o + "," + pads + ",1\n";
  const Measurement shape = parseMeasurement(shape_csv, "outputs", "shape.csv");
  ASSERT_EQ(shape.residualCount(), 6u);
  const std::vector<Complex> v = predict(truth, shape);
  std::string csv = "# forced-response RMS\noutput,pads,value,sigma_rel\n";
  for (std::size_t i = 0; i < shape.outputs.size(); ++i)
    csv += shape.outputs[i].output + "," + std::string(toString(shape.outputs[i].pads)) + "," + formatValue(v[i].real()) + ",0.05\n";
  const Measurement m = parseMeasurement(csv, "outputs", "outputs.csv");
  EXPECT_EQ(m.description, "forced-response RMS");
  const IdentificationResult r =
      identify(base, {m}, {{"roughness_level_offset_db", {}, {}, {}}, {"guidance_damping_degree", {}, {}, {}}}, {});
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
  EXPECT_NEAR(param(r, "roughness_level_offset_db").value, kTrueOffset, kOffsetTolDb);
  EXPECT_NEAR(param(r, "guidance_damping_degree").value, kTrueGuidanceDamping, kDampingRelTol * kTrueGuidanceDamping);
  EXPECT_TRUE(param(r, "guidance_damping_degree").identifiable);
  ASSERT_EQ(r.residuals.size(), 6u);
  EXPECT_EQ(r.residuals[0].quantity, "traction_force_rms_n (rigid pads)");
  // The damping degree is a parameter-file key through its case field.
  EXPECT_EQ(r.fitted_sources.at("drive.guidance_damping_degree"), "fit");
}

TEST(Identification, FittedParameterFileReadsBackWithProvenanceFit) {
  const Measurement m = synthetic("rail-elastic", "mobility_m_per_n_s", truthCase(), 20, 600, 30, false, 5);
  const IdentificationResult r = identify(elasticCase(), {m}, {{kPad, {}, {}, {}}, {kEta, {}, {}, {}}}, {});
  const std::string text = formatParameterFile(r.fitted_table, {"fitted", "two lines"}, r.fitted_sources);
  const ParameterTable back = ParameterTable::parse(text, "fitted.csv");
  EXPECT_EQ(back.entry(kPad).source, "fit");
  EXPECT_EQ(back.entry(kPad).value, param(r, kPad).value);  // shortest round-trip form: exact
  EXPECT_EQ(back.entry("rail.mass_per_length").source, "public");
  EXPECT_EQ(back.entries().size(), ParameterTable::reference().entries().size());
  EXPECT_TRUE(std::isinf(back.entry("contact.wheel_transverse_radius").value));
  EXPECT_NE(text.find("# two lines\n"), std::string::npos);
}

// Viscous track damping fitted as a coefficient: the optional key track.pad_damping_elastic, absent
// from the reference set, starts at the coefficient matched to the loss factor (37 kN*s/m^2) and is
// added to the fitted table with provenance fit (measured: within 1.3 std of the truth, std 2-3 %).
TEST(Identification, ViscousPadDampingIsRecoveredFromARailReceptance) {
  const std::string key = "track.pad_damping_elastic";
  constexpr double kTrueDamping_ns_m2 = 60e3;
  AnalysisCase base = elasticCase();
  base.track_damping = TrackDamping::kViscous;
  AnalysisCase truth = base;
  truth.set(key, kTrueDamping_ns_m2);
  for (std::uint64_t seed : kSeeds) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Measurement m = synthetic("rail-elastic", "receptance_m_per_n", truth, 20, 600, 30, false, seed);
    const IdentificationResult r = identify(base, {m}, {{key, {}, {}, {}}, {kPad, {}, {}, {}}}, {});
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
    EXPECT_NE(param(r, key).start, kTrueDamping_ns_m2);
    std::cout << "seed " << seed << ": " << key << " = " << param(r, key).value << " +- " << param(r, key).std_dev
              << " (truth " << kTrueDamping_ns_m2 << ", start " << param(r, key).start << ")\n";
    expectCovers(param(r, key), kTrueDamping_ns_m2);
    expectCovers(param(r, kPad), ParameterTable::reference().entry(kPad).value);
    EXPECT_EQ(r.fitted_sources.at(key), "fit");
    EXPECT_EQ(r.fitted_table.entry(key).value, param(r, key).value);
    EXPECT_EQ(r.derived.at("elastic.pad_damping_ns_m2"), param(r, key).value);
    // The fitted file reads back as a parameter file with the key.
    const ParameterTable back = ParameterTable::parse(formatParameterFile(r.fitted_table, {}, r.fitted_sources), "fit.csv");
    EXPECT_EQ(back.entry(key).source, "fit");
    EXPECT_EQ(TrackParameters::fromTable(back, PadPreset::kElastic, TrackDamping::kViscous).pad_damping_ns_m2,
              param(r, key).value);
  }
  // With hysteretic damping the coefficient acts nowhere: rejected, naming it.
  const Measurement m = synthetic("rail-elastic", "receptance_m_per_n", truth, 20, 600, 30, false, std::nullopt);
  try {
    identify(elasticCase(), {m}, {{key, {}, {}, {}}}, {});
    ADD_FAILURE() << "accepted a viscous key with hysteretic damping";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "--free " + key);
  }
}

TEST(Identification, ReferenceSetRoundTripsThroughTheWriter) {
  const ParameterTable& ref = ParameterTable::reference();
  const ParameterTable back = ParameterTable::parse(formatParameterFile(ref), "round_trip.csv");
  for (const auto& [key, e] : ref.entries()) {
    EXPECT_EQ(back.entry(key).value, e.value) << key;
    EXPECT_EQ(back.entry(key).unit, e.unit) << key;
    EXPECT_EQ(back.entry(key).source, e.source) << key;
    EXPECT_EQ(back.entry(key).meaning, e.meaning) << key;
  }
  EXPECT_THROW(formatParameterFile(ref, {}, {{"no.such.key", "fit"}}), ValidationError);
  EXPECT_THROW(formatParameterFile(ref, {}, {{"rail.mass_per_length", "guess"}}), ValidationError);
}

// The error names file:line and the column (field), and the rule.
void expectRejected(const std::string& text, const std::string& kind, const std::string& where, const std::string& column) {
  try {
    parseMeasurement(text, kind, "bad.csv");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const ValidationError& e) {
    EXPECT_NE(e.field().find(where), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(column), std::string::npos) << e.what();
  }
}

TEST(Identification, BadMeasurementFilesAreRejectedNamingFileLineAndColumn) {
  const std::string head = "# hammer test\nfrequency_hz,mobility_m_per_n_s\n";
  expectRejected(head + "10,1e-6\n20,abc\n", "rail", "bad.csv:4", "mobility_m_per_n_s");
  expectRejected(head + "10,nan\n", "rail", "bad.csv:3", "mobility_m_per_n_s");
  expectRejected(head + "10,inf\n", "rail", "bad.csv:3", "mobility_m_per_n_s");
  expectRejected(head + "10,-1e-6\n", "rail", "bad.csv:3", "mobility_m_per_n_s");
  expectRejected(head + "20,1e-6\n10,1e-6\n", "rail", "bad.csv:4", "frequency_hz");
  expectRejected(head + "10,1e-6,3\n", "rail", "bad.csv:3", "cells");
  expectRejected("frequency_hz,mobility_m_per_s\n10,1\n", "rail", "bad.csv:1 header column 2", "mobility_m_per_s");
  expectRejected("frequency_hz,phase_rad\n10,1\n", "rail", "bad.csv:1 header", "magnitude");
  expectRejected("mobility_m_per_n_s,frequency_hz\n1,10\n", "rail", "bad.csv:1 header column 1", "frequency_hz");
  // Torsion files use rad per N m.
  expectRejected(head + "10,1e-6\n", "torsion-wheel1", "bad.csv:2 header column 2", "mobility_m_per_n_s");
  expectRejected("frequency_hz,receptance_m_per_n,sigma_rel\n10,1e-9,0\n", "rail", "bad.csv:2", "sigma_rel");
  expectRejected("quantity,value_hz,sigma_hz\nbending_3,80,1\n", "frequencies", "bad.csv:2 quantity", "bending_3");
  expectRejected("quantity,value_hz,sigma_hz\nbending_1,80,1\nbending_1,81,1\n", "frequencies", "bad.csv:3 quantity", "once");
  expectRejected("speed_m_s,wheel,acceleration_rms_m_s2\n18,3,2\n", "axle-box", "bad.csv:2 wheel", "1 or 2");
  expectRejected("output,pads,value\nno_such_output,rigid,1\n", "outputs", "bad.csv:2 output", "traction_force_rms_n");
  expectRejected("output,pads,value\ntraction_force_rms_n,soft,1\n", "outputs", "bad.csv:2 pads", "soft");
  expectRejected("output,pads,value\ntraction_force_rms_n,rigid,0\n", "outputs", "bad.csv:2 value", "> 0");
  expectRejected("output,pads,value\ntraction_force_rms_n,rigid,1\ntraction_force_rms_n,rigid,2\n", "outputs",
                 "bad.csv:3 output", "once");
  expectRejected("# only a comment\n", "rail", "bad.csv", "header");
  expectRejected(head, "rail", "bad.csv", "row");
  EXPECT_THROW(parseMeasurement(head + "10,1\n", "hammer", "bad.csv"), ValidationError);
}

TEST(Identification, BadFreeParametersAreRejected) {
  const Measurement m = synthetic("rail-elastic", "mobility_m_per_n_s", truthCase(), 20, 600, 10, false, std::nullopt);
  EXPECT_THROW(identify(elasticCase(), {m}, {{"no.such.key", {}, {}, {}}}, {}), ValidationError);
  EXPECT_THROW(identify(elasticCase(), {m}, {{kPad, {}, {}, {}}, {kPad, {}, {}, {}}}, {}), ValidationError);
  EXPECT_THROW(identify(elasticCase(), {m}, {{kPad, 200e6, 300e6, {}}}, {}), ValidationError);  // start outside
  EXPECT_THROW(identify(elasticCase(), {m}, {}, {}), ValidationError);
  EXPECT_THROW(parseFreeParameter("key=1"), ValidationError);
  EXPECT_THROW(parseFreeParameter("key=2:1"), ValidationError);
  const FreeParameter p = parseFreeParameter("track.pad_loss_factor_elastic=:0.5");
  EXPECT_FALSE(p.lower.has_value());
  EXPECT_EQ(*p.upper, 0.5);
}

}  // namespace
}  // namespace wheelset::optimiser
