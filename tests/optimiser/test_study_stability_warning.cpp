// A study's linearised outputs at rows whose stationary regime is unstable (studyWarnings,
// design_study.hpp): one "# warning: " comment line in study.csv counting and listing those rows,
// the columns and the numbers as without it; none when every row is stable or no linearised
// output is asked; a note to request stability_margin_per_s when it is not among the outputs.

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::optimiser {
namespace {

// Elastic pads, coupling damping degree 0.01, creepage ratios 0.5, 1, 1.5, 2: the regime loses
// its stability between 1 and 1.5 (margins about -15.7, -4.5, +1.43, +2.8 1/s).
StudySpec creepageStudy(std::vector<CaseOutput> outputs) {
  StudySpec s;
  s.base.pads = PadPreset::kElastic;
  s.base.operating_point = OperatingPointKind::kCreepageRatio;
  s.base.creepage_ratio = 1.5;
  s.base.coupling_damping_degree = 0.01;
  s.variables = {{"creepage_ratio", 0.5, 2.0, 4}};
  s.outputs = std::move(outputs);
  s.threads = 1;
  return s;
}

struct Csv {
  std::vector<std::string> comments, data;
};

Csv csvOf(const StudySpec& s, const StudyResult& r) {
  std::ostringstream out;
  writeStudyCsv(out, s, r);
  std::istringstream in(out.str());
  Csv c;
  for (std::string line; std::getline(in, line);) (line.rfind('#', 0) == 0 ? c.comments : c.data).push_back(line);
  return c;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(StudyStabilityWarning, UnstableRowsCountedAndListed) {
  const StudySpec s = creepageStudy({CaseOutput::kTractionForceRms, CaseOutput::kStabilityMargin});
  const StudyResult r = runStudy(s);
  ASSERT_EQ(r.rows.size(), 4u);
  ASSERT_EQ(r.failed, 0);
  std::vector<std::size_t> unstable;
  for (std::size_t k = 0; k < r.rows.size(); ++k)
    if (r.rows[k].outcome.values.at("stability_margin_per_s") > 0) unstable.push_back(k + 1);
  ASSERT_EQ(unstable, (std::vector<std::size_t>{3, 4}));

  const std::vector<std::string> w = studyWarnings(s, r);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("2 of 4 evaluated rows have an unstable stationary regime (stability_margin_per_s > 0)", 0), 0u)
      << w[0];
  EXPECT_TRUE(contains(w[0], "(traction_force_rms_n)")) << w[0];
  EXPECT_TRUE(contains(w[0], "no steady state")) << w[0];
  EXPECT_TRUE(contains(w[0], "stability_margin_per_s <= 0")) << w[0];
  EXPECT_TRUE(contains(w[0], "time-domain outputs")) << w[0];
  EXPECT_TRUE(contains(w[0], "rows 3, 4,")) << w[0];

  const Csv c = csvOf(s, r);
  ASSERT_EQ(c.comments.size(), 3u);  // design study, base case, the warning
  EXPECT_EQ(c.comments[2], "# warning: " + w[0]);
  // The columns and the rows as without the warning.
  ASSERT_EQ(c.data.size(), 5u);
  EXPECT_EQ(c.data[0], "creepage_ratio,traction_force_rms_n,stability_margin_per_s,error");
  EXPECT_EQ(c.data[3].rfind("1.5,1933.88202413663", 0), 0u) << c.data[3];
}

TEST(StudyStabilityWarning, NoneWhenStableOrNoLinearOutput) {
  StudySpec stable = creepageStudy({CaseOutput::kTractionForceRms, CaseOutput::kStabilityMargin});
  stable.variables = {{"creepage_ratio", 0.5, 1.0, 2}};
  const StudyResult rs = runStudy(stable);
  EXPECT_TRUE(studyWarnings(stable, rs).empty());
  EXPECT_EQ(csvOf(stable, rs).comments.size(), 2u);  // as before

  // Unstable rows, but no linearised output: the margin itself is what was asked.
  const StudySpec margin_only = creepageStudy({CaseOutput::kStabilityMargin, CaseOutput::kStationaryCreepage});
  EXPECT_TRUE(studyWarnings(margin_only, runStudy(margin_only)).empty());
}

TEST(StudyStabilityWarning, AsksForTheMarginWhenItIsNotRequested) {
  const StudySpec s = creepageStudy({CaseOutput::kTractionForceRms, CaseOutput::kCouplingTorqueRms});
  const StudyResult r = runStudy(s);
  const std::vector<std::string> w = studyWarnings(s, r);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(contains(w[0], "(traction_force_rms_n, coupling_torque_rms_nm)")) << w[0];
  EXPECT_TRUE(contains(w[0], "request stability_margin_per_s alongside")) << w[0];
  const Csv c = csvOf(s, r);
  EXPECT_EQ(c.data[0], "creepage_ratio,traction_force_rms_n,coupling_torque_rms_nm,error");
}

}  // namespace
}  // namespace wheelset::optimiser
