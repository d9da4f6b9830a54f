// Every validation rule rejects its bad input with a message naming the field, the value and
// the rule; NaN and infinity never pass.

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "wheelset/numerics/frequency_grid.hpp"
#include "wheelset/parameters/parameter_file.hpp"
#include "wheelset/parameters/parameter_table.hpp"
#include "wheelset/wheelset/torsion_model.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Expects f() to throw a ValidationError whose field and message contain `field`.
void expectRejected(const std::function<void()>& f, const std::string& field, const std::string& rule_part = "") {
  try {
    f();
    ADD_FAILURE() << "accepted bad " << field;
  } catch (const ValidationError& e) {
    EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Violated constraint"), std::string::npos) << e.what();
    if (!rule_part.empty()) {
      EXPECT_NE(e.rule().find(rule_part), std::string::npos) << e.what();
    }
  }
}

struct FieldCase {
  std::string field;
  std::function<void(WheelsetParameters&)> corrupt;
};

class WheelsetValidation : public ::testing::TestWithParam<FieldCase> {};

TEST_P(WheelsetValidation, RejectsTheBadFieldByName) {
  WheelsetParameters p = WheelsetParameters::reference();
  GetParam().corrupt(p);
  expectRejected([&] { p.validate(); }, GetParam().field);
  expectRejected([&] { TorsionModel m(p); }, GetParam().field);  // models validate on construction
}

INSTANTIATE_TEST_SUITE_P(
    AllFields, WheelsetValidation,
    ::testing::Values(
        FieldCase{"material.youngs_modulus", [](auto& p) { p.material.youngs_modulus_pa = -1; }},
        FieldCase{"material.shear_modulus", [](auto& p) { p.material.shear_modulus_pa = kNaN; }},
        FieldCase{"material.density", [](auto& p) { p.material.density_kg_m3 = 0; }},
        FieldCase{"material.poisson_ratio", [](auto& p) { p.material.poisson_ratio = 0.5; }},
        FieldCase{"axle.length", [](auto& p) { p.axle_length_m = kInf; }},
        FieldCase{"axle.wheel_seat_from_end", [](auto& p) { p.wheel_seat_m = 1.5; }},
        FieldCase{"axle.crown_position", [](auto& p) { p.crown_position_m = 0.0; }},
        FieldCase{"axle.crown_position", [](auto& p) { p.crown_position_m = 3.0; }},
        FieldCase{"axle.mean_diameter", [](auto& p) { p.mean_diameter_m = -0.2; }},
        FieldCase{"axle.bending_diameter", [](auto& p) { p.bending_diameter_m = kNaN; }},
        FieldCase{"axle.running_circle_spacing", [](auto& p) { p.running_circle_spacing_m = 3.0; }},
        FieldCase{"wheel.radius_new", [](auto& p) { p.wheel.radius_new_m = -0.6; }},
        FieldCase{"wheel.radius_half_worn", [](auto& p) { p.wheel.radius_new_m = 0.6; }},
        FieldCase{"wheel.radius_worn", [](auto& p) { p.wheel.radius_worn_m = 0.61; }},
        FieldCase{"wheel.ring_inner_radius", [](auto& p) { p.wheel.ring_inner_radius_m = 0.59; }},
        FieldCase{"wheel.core_axial_inertia", [](auto& p) { p.wheel.core_axial_inertia_kgm2 = -1; }},
        FieldCase{"wheel.ring_width", [](auto& p) { p.wheel.ring_width_m = 0; }},
        FieldCase{"wheel.mass_new", [](auto& p) { p.wheel.mass_new_kg = 300; }},
        FieldCase{"wheel.diametral_inertia_ratio", [](auto& p) { p.wheel.diametral_inertia_ratio = kNaN; }},
        FieldCase{"crown.axial_inertia", [](auto& p) { p.crown_axial_inertia_kgm2 = -1; }},
        FieldCase{"crown.mass", [](auto& p) { p.crown_mass_kg = kInf; }},
        FieldCase{"crown.diametral_inertia_ratio", [](auto& p) { p.crown_diametral_inertia_ratio = -0.1; }},
        FieldCase{"axle_box.mass", [](auto& p) { p.axle_box_mass_kg = -250; }},
        FieldCase{"axle_box.half_spacing", [](auto& p) { p.axle_box_half_spacing_m = 1.5; }},
        FieldCase{"wheelset.modal_damping_ratio", [](auto& p) { p.modal_damping_ratio = 1.0; }}),
    [](const auto& info) {
      std::string n = info.param.field + "_" + std::to_string(info.index);
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(ValidationMessage, NamesFieldValueAndRule) {
  WheelsetParameters p = WheelsetParameters::reference();
  p.axle_length_m = -1;
  try {
    p.validate();
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_STREQ(e.what(), "Invalid input. axle.length = -1. Violated constraint: axle.length > 0");
  }
}

TEST(ValidationMessage, AnEchoedValueFieldAndRuleAreCutSoAMegabyteNeverReachesTheMessage) {
  const std::string huge(1 << 20, 'x');  // a 1 MB value, as a request may carry
  const ValidationError e("case.overrides." + huge, "'" + huge + "'", "a key of the parameter set: " + huge);
  EXPECT_LE(e.value().size(), kMaxEchoedValueChars);
  EXPECT_LE(e.field().size(), kMaxEchoedFieldChars);
  EXPECT_LE(e.rule().size(), kMaxEchoedRuleChars);
  EXPECT_NE(e.value().find("(1048578 characters)"), std::string::npos) << e.value();
  EXPECT_EQ(e.field().rfind("case.overrides.xxx", 0), 0u) << e.field();  // the field's start is kept
  // Below the 8 KiB a gRPC client accepts for the status message, with room for a prefix.
  constexpr std::size_t kMetadataLimitBytes = 8192;
  EXPECT_LT(std::string(e.what()).size(), kMetadataLimitBytes / 2);
  // A short value is left as it is, and cutting a cut text changes nothing (renaming re-cuts).
  EXPECT_EQ(cutForMessage("0.25", kMaxEchoedValueChars), "0.25");
  EXPECT_EQ(cutForMessage(e.value(), kMaxEchoedValueChars), e.value());
}

TEST(ValidationMessage, ACutNeverSplitsAUtf8Character) {
  std::string text;
  for (int i = 0; i < 300; ++i) text += "\xc3\xa9";  // e-acute, two bytes each
  const std::string cut = cutForMessage(text, kMaxEchoedValueChars);
  EXPECT_LE(cut.size(), kMaxEchoedValueChars);
  const std::string kept = cut.substr(0, cut.find("..."));
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.size() % 2, 0u) << "a character was split: " << kept.size() << " bytes kept";
}

TEST(ValidationMessage, ADomainErrorKeepsItsKindWhenRenamedAsTheUserTypedIt) {
  try {
    requireInDomain(false, "drive.speed", 100, "the motor drives at this speed");
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_TRUE(e.outsideDomain());
    EXPECT_EQ(std::string(e.what()).rfind("Outside the model's domain. drive.speed = 100.", 0), 0u) << e.what();
    const ValidationError r = e.renamed("case.speed_m_s");
    EXPECT_TRUE(r.outsideDomain());
    EXPECT_EQ(r.value(), "100");
    EXPECT_EQ(r.rule(), e.rule());
  }
  // Library names replaced in the field and the rule, the kind (input) kept.
  const ValidationError e("time.duration", "5", "time.sample_rate * time.duration <= 1e8 samples");
  const ValidationError t = withTypedNames(e, {{"time.sample_rate", "--sample-rate"}, {"time.duration", "--duration"}});
  EXPECT_EQ(t.field(), "--duration");
  EXPECT_EQ(t.rule(), "--sample-rate * --duration <= 1e8 samples");
  EXPECT_FALSE(t.outsideDomain());
  EXPECT_EQ(withTypedNames(e, {{"time.", ""}}).rule(), "sample_rate * duration <= 1e8 samples");
}

TEST(WearState, ParsesTheThreeStatesAndRejectsOthers) {
  EXPECT_EQ(parseWearState("half-worn"), WearState::kHalfWorn);
  expectRejected([] { parseWearState("medium", "--wear"); }, "--wear", "new, half-worn, worn");
}

// The reference set as text, rebuilt from the embedded table.
std::string referenceSetText() {
  std::string text = "key,value,unit,source,meaning\n";
  for (const auto& [k, e] : ParameterTable::reference().entries())
    text += k + "," + formatValue(e.value) + "," + e.unit + "," + e.source + "," + e.meaning + "\n";
  return text;
}

const char* kGoodTable =
    "# comment\n"
    "key,value,unit,source,meaning\n"
    "axle.length,2.784,m,fit,axle length, with a comma\n";

TEST(ParameterTable, ParsesValuesUnitsAndProvenance) {
  const auto t = ParameterTable::parse(kGoodTable, "t.csv");
  EXPECT_DOUBLE_EQ(t.get("axle.length", "m"), 2.784);
  EXPECT_EQ(t.entry("axle.length").source, "fit");
  EXPECT_EQ(t.entry("axle.length").meaning, "axle length, with a comma");
  EXPECT_TRUE(t.unusedKeys().empty());
}

TEST(ParameterTable, LoaderErrorsNameFileLineKeyAndRule) {
  const std::string h = "key,value,unit,source,meaning\n";
  expectRejected([] { ParameterTable::parse("k,v\n", "t.csv"); }, "t.csv:1 header");
  expectRejected([&] { ParameterTable::parse(h + "a,1,m,fit,x\na,2,m,fit,y\n", "t.csv"); }, "t.csv:3 a",
                 "once");
  expectRejected([&] { ParameterTable::parse(h + "a,abc,m,fit,x\n", "t.csv"); }, "t.csv:2 a", "number");
  expectRejected([&] { ParameterTable::parse(h + "a,nan,m,fit,x\n", "t.csv"); }, "t.csv:2 a", "number");
  expectRejected([&] { ParameterTable::parse(h + "a,1,m,guess,x\n", "t.csv"); }, "a.source");
  expectRejected([&] { ParameterTable::parse(h + "a,1,m,fit\n", "t.csv"); }, "t.csv:2", "5 fields");
  const auto t = ParameterTable::parse(h + "a,1,mm,fit,x\nb,inf,m,fit,y\n", "t.csv");
  expectRejected([&] { t.get("a", "m"); }, "t.csv:2 a.unit", "'m'");
  expectRejected([&] { t.get("b", "m"); }, "t.csv:3 b", "finite");
  EXPECT_EQ(t.get("b", "m", /*allow_inf=*/true), kInf);
  expectRejected([&] { t.get("missing", "m"); }, "t.csv missing", "present");
  expectRejected([] { ParameterTable::load("/nonexistent/params.csv"); }, "parameter file", "exists");
}

TEST(ParameterTable, ReferenceSetLoadsAndCarriesProvenance) {
  const auto& t = ParameterTable::reference();
  for (const auto& [k, e] : t.entries()) EXPECT_FALSE(e.source.empty()) << k;
  EXPECT_NO_THROW(WheelsetParameters::fromTable(t));
}

TEST(ParameterFile, EveryKeyOfTheReferenceSetIsReadAndAnUnknownKeyIsRejected) {
  EXPECT_NO_THROW(validateParameterFile(ParameterTable::reference()));
  std::string text = referenceSetText();
  text += "axle.lenght,2.784,m,user,a misspelt key\n";
  expectRejected([&] { validateParameterFile(ParameterTable::parse(text, "user.csv")); }, "user.csv:", "every key");
}

TEST(FrequencyGrid, RejectsEmptyUnsortedNonPositiveAndNonFinite) {
  expectRejected([] { FrequencyGrid({}); }, "frequency_grid.size");
  expectRejected([] { FrequencyGrid({1.0, 3.0, 2.0}); }, "frequency_grid[1]", "frequency_grid[2]");
  expectRejected([] { FrequencyGrid({1.0, 1.0}); }, "frequency_grid[0]");
  expectRejected([] { FrequencyGrid({0.0, 1.0}); }, "frequency_grid[0]", "> 0");
  expectRejected([] { FrequencyGrid({1.0, kNaN}); }, "frequency_grid[1]", "finite");
  expectRejected([] { FrequencyGrid::linear(10.0, 5.0, 10); }, "f_min");
  expectRejected([] { FrequencyGrid::linear(1.0, 5.0, 1); }, "points");
}

}  // namespace
}  // namespace wheelset
