// The optional viscous track damping keys (track_damping_keys.hpp): a key present gives the same
// receptance as the coefficient set on TrackParameters directly, by a parameter file and by a case
// override; absent keys leave the matched coefficients exactly; bad values are rejected naming the
// key.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rejected_field.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/parameters/parameter_file.hpp"
#include "wheelset/parameters/parameter_writer.hpp"
#include "wheelset/vertical/track_damping_keys.hpp"

namespace wheelset {
namespace {

// 2-700 Hz: the vertical model's band, across both cut-on peaks and the anti-resonance.
const FrequencyGrid kGrid = FrequencyGrid::logarithmic(2.0, 700.0, 200);
// Given coefficients, distinct from the matched ones (37-74 kN*s/m^2 for the reference presets).
constexpr double kPadDamping_ns_m2 = 60e3;
constexpr double kBallastDamping_ns_m2 = 150e3;

// The table of a parameter file holding the reference set plus the rows, read back from its text.
ParameterTable fileWith(const std::vector<std::pair<std::string, double>>& rows) {
  ParameterTable t = ParameterTable::reference();
  for (const auto& [key, value] : rows) t = withViscousDamping(t, key, value);
  const ParameterTable back = ParameterTable::parse(formatParameterFile(t), "with_viscous_keys.csv");
  validateParameterFile(back);  // the keys are known keys, not misspelt ones
  return back;
}

TEST(TrackDampingKeys, PresentKeyGivesTheSameReceptanceAsTheCoefficientSetDirectly) {
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    SCOPED_TRACE(std::string(toString(preset)));
    const ParameterTable file = fileWith({{padDampingKey(preset), kPadDamping_ns_m2}, {kBallastDampingKey, kBallastDamping_ns_m2}});
    const TrackParameters from_file = TrackParameters::fromTable(file, preset, TrackDamping::kViscous);
    TrackParameters direct = TrackParameters::reference(preset, TrackDamping::kViscous);
    const TrackParameters matched = direct;
    direct.pad_damping_ns_m2 = kPadDamping_ns_m2;
    direct.ballast_damping_ns_m2 = kBallastDamping_ns_m2;
    // The case route: overrides of a set that lacks the keys.
    AnalysisCase c;
    c.pads = preset;
    c.track_damping = TrackDamping::kViscous;
    c.set(padDampingKey(preset), kPadDamping_ns_m2);
    c.set(kBallastDampingKey, kBallastDamping_ns_m2);
    const TrackParameters from_case = TrackParameters::fromTable(parameterTable(c), preset, c.track_damping);
    EXPECT_EQ(c.get(padDampingKey(preset)), kPadDamping_ns_m2);
    const std::vector<Complex> a = railReceptance(direct, kGrid), b = railReceptance(from_file, kGrid),
                               d = railReceptance(from_case, kGrid), m = railReceptance(matched, kGrid);
    int changed = 0;
    for (std::size_t n = 0; n < kGrid.size(); ++n) {
      EXPECT_EQ(b[n], a[n]) << kGrid[n] << " Hz";  // the same arithmetic on the same numbers
      EXPECT_EQ(d[n], a[n]) << kGrid[n] << " Hz";
      changed += m[n] != a[n] ? 1 : 0;
    }
    EXPECT_EQ(changed, static_cast<int>(kGrid.size()));  // and the keys do change it
  }
}

TEST(TrackDampingKeys, AbsentKeysLeaveTheMatchedCoefficients) {
  for (PadPreset preset : {PadPreset::kElastic, PadPreset::kRigid}) {
    SCOPED_TRACE(std::string(toString(preset)));
    const TrackParameters h = TrackParameters::reference(preset, TrackDamping::kHysteretic);
    const TrackParameters matched = h.withViscousMatchedAt(characteristicFrequencies(h).sleeper_antiresonance_hz);
    const TrackParameters v = TrackParameters::reference(preset, TrackDamping::kViscous);
    EXPECT_EQ(v.pad_damping_ns_m2, matched.pad_damping_ns_m2);
    EXPECT_EQ(v.ballast_damping_ns_m2, matched.ballast_damping_ns_m2);
    AnalysisCase c;
    c.pads = preset;
    EXPECT_EQ(c.get(padDampingKey(preset)), matched.pad_damping_ns_m2);  // what a fit starts from
    EXPECT_EQ(c.get(kBallastDampingKey), matched.ballast_damping_ns_m2);
    EXPECT_TRUE(c.overrides.empty());
    // With hysteretic damping a present key changes nothing.
    const ParameterTable file = fileWith({{padDampingKey(preset), kPadDamping_ns_m2}});
    const std::vector<Complex> with_key = railReceptance(TrackParameters::fromTable(file, preset, TrackDamping::kHysteretic), kGrid);
    const std::vector<Complex> reference = railReceptance(h, kGrid);
    for (std::size_t n = 0; n < kGrid.size(); ++n) EXPECT_EQ(with_key[n], reference[n]) << kGrid[n] << " Hz";
  }
}

TEST(TrackDampingKeys, BadValuesAreRejectedNamingTheKey) {
  const std::string key = padDampingKey(PadPreset::kRigid);
  const ParameterTable negative = withViscousDamping(ParameterTable::reference(), key, -1.0);
  EXPECT_EQ(rejectedField([&] { TrackParameters::fromTable(negative, PadPreset::kRigid, TrackDamping::kViscous); }), key);
  // Read whatever the damping model: a bad file is bad either way.
  EXPECT_EQ(rejectedField([&] { TrackParameters::fromTable(negative, PadPreset::kRigid, TrackDamping::kHysteretic); }), key);
  const ParameterTable nan = withViscousDamping(ParameterTable::reference(), kBallastDampingKey,
                                                std::numeric_limits<double>::quiet_NaN());
  EXPECT_NE(rejectedField([&] { TrackParameters::fromTable(nan, PadPreset::kElastic, TrackDamping::kViscous); })
                .find(kBallastDampingKey),
            std::string::npos);
  // A file row: NaN is not a number, a wrong unit is named with the key.
  const std::string header = "key,value,unit,source,meaning\n";
  EXPECT_NE(rejectedField([&] { ParameterTable::parse(header + key + ",nan,N*s/m^2,user,c_p\n", "f.csv"); }).find(key),
            std::string::npos);
  const ParameterTable wrong_unit = ParameterTable::parse(header + key + ",5e4,N*s/m,user,c_p\n", "f.csv");
  EXPECT_NE(rejectedField([&] { viscousDampingFromTable(wrong_unit, key); }).find(key), std::string::npos);
  // Through a case: a negative override fails where the track is built, naming the key; NaN at
  // validation; a key that is not one of the optional ones stays unknown.
  AnalysisCase c;
  c.pads = PadPreset::kRigid;
  c.track_damping = TrackDamping::kViscous;
  c.set(key, -5.0);
  EXPECT_EQ(rejectedField([&] { caseVertical(c, parameterTable(c), caseWheelset(c, parameterTable(c))); }), key);
  c.overrides[key] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rejectedField([&] { c.validate(); }), "case.overrides." + key);
  AnalysisCase unknown;
  EXPECT_EQ(rejectedField([&] { unknown.set("track.pad_damping_soft", 1.0); }), "track.pad_damping_soft");
}

}  // namespace
}  // namespace wheelset
