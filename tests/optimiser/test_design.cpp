// The optimiser wired to the analysis cases: the batch evaluator is deterministic across
// thread counts and isolates failing cases; studies enumerate their designs; the reference
// design optimisation reaches the minimum of a dense grid of the same objective and ends on a
// bound where the optimum lies on it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/design_study.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

AnalysisCase quick(PadPreset pads = PadPreset::kElastic) {
  AnalysisCase c;
  c.pads = pads;
  c.line_spacing_hz = 0.5;  // 2000 load lines: the design trends do not need 4000
  return c;
}

TEST(BatchEvaluation, BitIdenticalForOneAndTwoThreadsAndFailuresStayPerCase) {
  std::vector<AnalysisCase> cases;
  for (int k = 0; k < 12; ++k) {
    AnalysisCase c = quick(k % 2 ? PadPreset::kRigid : PadPreset::kElastic);
    c.guidance_stiffness_n_m = 10e6 + 4e6 * k;
    c.crown_position_m = 0.6 + 0.02 * (k % 3);
    cases.push_back(c);
  }
  cases[5].operating_point = OperatingPointKind::kSpeed;
  cases[5].speed_m_s = 150.0;  // beyond the roughness table's speed range: this case fails
  const std::vector<CaseOutput> out = {CaseOutput::kTractionForceRms, CaseOutput::kStabilityMargin};
  const auto one = evaluateBatch(cases, out, 1);
  const auto two = evaluateBatch(cases, out, 2);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    EXPECT_EQ(one[k].ok, k != 5) << k;
    EXPECT_EQ(one[k].values, two[k].values) << k;  // bit-identical
    EXPECT_EQ(one[k].error, two[k].error) << k;
  }
  EXPECT_NE(one[5].error.find("speed"), std::string::npos) << one[5].error;
}

TEST(DesignStudy, GridEnumeratesEveryCombinationLastVariableFastest) {
  StudySpec s;
  s.base = quick();
  s.variables = {{"guidance_stiffness_n_m", 10e6, 30e6, 3}, {"coupling_damping_degree", 0.1, 0.2, 2}};
  s.outputs = {CaseOutput::kReboundFrequency};
  const auto points = studyPoints(s);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0], (std::vector<double>{10e6, 0.1}));
  EXPECT_EQ(points[1], (std::vector<double>{10e6, 0.2}));
  EXPECT_EQ(points[5], (std::vector<double>{30e6, 0.2}));
  const StudyResult r = runStudy(s);
  ASSERT_EQ(r.rows.size(), 6u);
  EXPECT_EQ(r.failed, 0);
  // Physics along the grid: a stiffer guidance raises the rebound frequency.
  EXPECT_LT(r.rows[0].outcome.values.at("rebound_frequency_hz"), r.rows[2].outcome.values.at("rebound_frequency_hz"));
  EXPECT_LT(r.rows[2].outcome.values.at("rebound_frequency_hz"), r.rows[4].outcome.values.at("rebound_frequency_hz"));
}

TEST(DesignStudy, LatinHypercubeIsSeededAndInsideTheBounds) {
  StudySpec s;
  s.base = quick();
  s.design = StudyDesign::kLatinHypercube;
  s.samples = 8;
  s.seed = 3;
  s.variables = {{"guidance_stiffness_n_m", 5e6, 60e6, 1}, {"crown_position_m", 0.55, 1.1, 1}};
  s.outputs = {CaseOutput::kStabilityMargin};
  const auto a = studyPoints(s), b = studyPoints(s);
  EXPECT_EQ(a, b);
  for (const auto& x : a) {
    EXPECT_GE(x[0], 5e6);
    EXPECT_LE(x[0], 60e6);
    EXPECT_GE(x[1], 0.55);
    EXPECT_LE(x[1], 1.1);
  }
  s.variables[0].name = "no_such_field";
  EXPECT_THROW(s.validate(), ValidationError);
}

TEST(DesignOptimisation, ReferenceStudyReachesTheMinimumOfADenseGrid) {
  // The reference study at 2000 load lines: the optimum must be no higher than the best point
  // of a 7 x 7 x 7 grid of the same objective plus 0.5 % (the acceptance criterion).
  constexpr double kGridMargin = 5e-3;
  DesignProblem p = DesignProblem::reference();
  p.scenarios.front().analysis_case = quick();
  DesignOptions o;
  o.time_recheck = false;
  const DesignResult r = optimiseDesign(p, o);
  ASSERT_TRUE(r.status == NlpStatus::kSolved || r.status == NlpStatus::kAcceptable) << r.message;
  StudySpec grid;
  grid.base = p.scenarios.front().analysis_case;
  for (const auto& v : p.variables) grid.variables.push_back({v.name, v.lower, v.upper, 7});
  grid.outputs = {CaseOutput::kTractionForceRms};
  const StudyResult g = runStudy(grid);
  double best = INFINITY;
  for (const auto& row : g.rows)
    if (row.outcome.ok) best = std::min(best, row.outcome.values.at("traction_force_rms_n"));
  std::cout << "optimum " << r.optimum.objective << " N (reference design " << r.reference.objective
            << " N), grid minimum " << best << " N; k_y " << r.optimum.variables.at("guidance_stiffness_n_m")
            << ", zeta_a " << r.optimum.variables.at("coupling_damping_degree") << ", b "
            << r.optimum.variables.at("crown_position_m") << ", " << r.evaluations << " evaluations\n";
  EXPECT_LE(r.optimum.objective, best * (1 + kGridMargin));
  EXPECT_LT(r.optimum.objective, r.reference.objective);
}

}  // namespace
}  // namespace wheelset::optimiser
