// Issue 15: what can be checked before a study, a fit or a Hopf diagram runs is checked then,
// named as the caller's user typed it (the study's levels, identify's free keys, hopf's
// degrees); a study point that still fails at run time records the error in its row and the
// study goes on, a numerical failure saying so rather than "Invalid input".

#include <gtest/gtest.h>

#include <string>

#include "rejected_field.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/design_study.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/optimiser/identification_report.hpp"

namespace wheelset::optimiser {
namespace {

StudySpec seedStudy(double lower, double upper, int levels, StudyDesign design = StudyDesign::kGrid) {
  StudySpec s;
  s.variables = {{"seed", lower, upper, levels}};
  s.outputs = {CaseOutput::kEfficiency};
  s.design = design;
  s.samples = 4;
  return s;
}

TEST(StudyLevels, EveryGridLevelMustBeAValueItsFieldTakes) {
  // seed over [1, 3]: 3 levels are 1, 2, 3; 5 levels put 1.5 among them (an aborted study, before).
  EXPECT_EQ(rejectedField([] { seedStudy(1, 3, 3).validate(); }), "");
  try {
    seedStudy(1, 3, 5).validate();
    FAIL() << "accepted a seed level 1.5";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "study.variables[0].levels");
    EXPECT_EQ(e.value(), "1.5");
    EXPECT_NE(e.rule().find("level 2 of 5"), std::string::npos) << e.what();
    EXPECT_NE(e.rule().find("case.seed is an integer"), std::string::npos) << e.what();
  }
  // A Latin hypercube samples inside the range: never only integers.
  EXPECT_EQ(rejectedField([] { seedStudy(1, 3, 1, StudyDesign::kLatinHypercube).validate(); }),
            "study.variables[0].name");
  // A level the case's own rules refuse: a crown position of 0 m.
  StudySpec crown;
  crown.variables = {{"crown_position_m", 0.0, 1.0, 3}};
  crown.outputs = {CaseOutput::kEfficiency};
  EXPECT_EQ(rejectedField([&] { crown.validate(); }), "study.variables[0].levels");
}

TEST(StudyRows, APointTheModelCannotSolveRecordsItsErrorAndTheStudyGoesOn) {
  // Speeds 19, 20, 21 m/s: the torsion mode is oscillatory at 19, overdamped at 20 (a
  // numerical failure: the frequency does not exist), and 21 m/s is above synchronism.
  StudySpec s;
  s.base.operating_point = OperatingPointKind::kSpeed;
  s.base.speed_m_s = 19.0;
  s.variables = {{"speed_m_s", 19.0, 21.0, 3}};
  s.outputs = {CaseOutput::kTorsionFrequency};
  s.threads = 1;
  const StudyResult r = runStudy(s);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.failed, 2);
  EXPECT_TRUE(r.rows[0].outcome.ok) << r.rows[0].outcome.error;
  EXPECT_EQ(r.rows[1].outcome.error.rfind(kNumericalErrorPrefix, 0), 0u) << r.rows[1].outcome.error;
  EXPECT_NE(r.rows[1].outcome.error.find("torsion_frequency_hz"), std::string::npos) << r.rows[1].outcome.error;
  EXPECT_NE(r.rows[2].outcome.error.find("case.speed_m_s"), std::string::npos) << r.rows[2].outcome.error;
}

// Closed-form track frequencies: parsing them needs no model.
constexpr const char* kFrequencyFile =
    "quantity,value_hz,sigma_hz\nsleeper_antiresonance_elastic,120,2\nrail_cut_on_lower_elastic,160,3\n";

TEST(IdentifyFreeKeys, AnUnknownKeyIsRefusedBeforeTheFitNamingTheOptionAndTheKey) {
  const std::vector<MeasurementText> data = {{"frequencies", "lab.csv", kFrequencyFile}};
  AnalysisCase elastic;
  elastic.pads = PadPreset::kElastic;
  auto freeList = [](const std::string& list) { return AnalysisOptions({{"free", list}}, "request.options."); };
  EXPECT_NO_THROW(validateIdentification(elastic, data, freeList("track.pad_stiffness_elastic")));
  try {
    validateIdentification(elastic, data, freeList("track.pad_stiffness_elastic,track.no_such_key"));
    FAIL() << "accepted an unknown free key";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), "request.options.free");
    EXPECT_EQ(e.value(), "'track.no_such_key'");
  }
  EXPECT_EQ(rejectedField([&] { validateIdentification(elastic, data, freeList("seed")); }), "request.options.free seed");
  EXPECT_EQ(rejectedField([&] {
              validateIdentification(elastic, data, freeList("track.pad_stiffness_elastic,track.pad_stiffness_elastic"));
            }),
            "request.options.free track.pad_stiffness_elastic");
}

TEST(HopfOptions, DecreasingDegreesAreRefusedBeforeTheDiagramNamingTheOption) {
  const AnalysisCase c;
  auto degrees = [](const std::string& list) { return AnalysisOptions({{"degrees", list}}, "request.options."); };
  EXPECT_EQ(rejectedField([&] { validateHopf(c, degrees("0,0.02,0.01")); }), "request.options.degrees[2]");
  EXPECT_EQ(rejectedField([&] { validateHopf(c, degrees("0,0.01,0.02")); }), "");
}

}  // namespace
}  // namespace wheelset::optimiser
