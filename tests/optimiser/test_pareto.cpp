// The Pareto front of the traction RMS against the stability margin: its anchor is the
// unconstrained-in-B optimum, every point satisfies its bound when evaluated independently,
// the front is monotone, and the margin it trades is the larger of the two mode real parts it
// constrains (the smooth reformulation is exact where it is used).

#include <gtest/gtest.h>

#include <cmath>

#include "wheelset/optimiser/batch_evaluation.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/pareto.hpp"

namespace wheelset::optimiser {
namespace {

ParetoSpec quickSpec(int points) {
  AnalysisCase c;
  c.line_spacing_hz = 0.5;  // 2000 load lines: the design trends do not need 4000
  ParetoSpec s;
  s.problem = DesignProblem::reference(c);
  s.points = points;
  return s;
}

const ParetoResult& quickFront() {
  static const ParetoResult r = paretoFront(quickSpec(10));
  return r;
}

TEST(ParetoFront, TenMonotonePointsEachWithinItsBoundAndTheMarginIsTheLargerModeRealPart) {
  // Ipopt's constraint tolerance (relative to the bound, design_model.hpp) plus round-off.
  constexpr double kBoundTol = 1e-5;  // 1/s
  const ParetoSpec spec = quickSpec(10);
  const ParetoResult& r = quickFront();
  ASSERT_EQ(r.points.size(), 10u);
  EXPECT_TRUE(r.monotone);
  EXPECT_EQ(r.versus_scenario, DesignProblem::kDescendingScenario);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const ParetoPoint& p = r.points[i];
    EXPECT_TRUE(p.status == NlpStatus::kSolved || p.status == NlpStatus::kAcceptable) << i << " " << p.message;
    EXPECT_FALSE(p.dominated) << i;
    if (i > 0) {
      EXPECT_LE(p.versus, p.bound + kBoundTol) << i;
      EXPECT_GE(p.objective, r.points[i - 1].objective * (1 - 1e-5)) << i;  // tighter: never better
    }
  }
  // Independently: the margin at each design is the larger of the two mode real parts.
  std::vector<AnalysisCase> cases;
  for (const auto& p : r.points) {
    AnalysisCase c = spec.problem.scenarios[2].analysis_case;
    for (const auto& [k, v] : p.variables) c.set(k, v);
    cases.push_back(c);
  }
  const auto e = evaluateBatch(cases, {CaseOutput::kStabilityMargin, CaseOutput::kReboundRealPart, CaseOutput::kTorsionRealPart});
  for (std::size_t i = 0; i < e.size(); ++i) {
    ASSERT_TRUE(e[i].ok) << e[i].error;
    const auto& v = e[i].values;
    EXPECT_DOUBLE_EQ(v.at("stability_margin_per_s"), std::max(v.at("rebound_real_part_per_s"), v.at("torsion_real_part_per_s"))) << i;
    EXPECT_DOUBLE_EQ(v.at("stability_margin_per_s"), r.points[i].versus) << i;
  }
  // The trade-off is real: the tight end costs more than the loose end.
  EXPECT_GT(r.points.back().objective, 1.5 * r.points.front().objective);
}

TEST(ParetoFront, ItsLooseAnchorIsTheOptimumWithoutAnyMarginBound) {
  // Two routes to A's optimum: the front's first point, and optimiseDesign on the problem
  // without the margin bound; the same solve, so the same bits but for Ipopt's determinism.
  constexpr double kSameOptimumRelTol = 1e-9;
  ParetoSpec spec = quickSpec(10);
  std::erase_if(spec.problem.constraints, [](const OutputBound& b) { return b.output == CaseOutput::kStabilityMargin; });
  DesignOptions o;
  o.time_recheck = false;
  o.report = false;
  const DesignResult d = optimiseDesign(spec.problem, o);
  EXPECT_NEAR(quickFront().points.front().objective, d.optimum.objective, kSameOptimumRelTol * d.optimum.objective);
}

TEST(ParetoFront, BadSpecificationsAreRejectedByName) {
  ParetoSpec s = quickSpec(1);
  EXPECT_THROW(s.validate(), ValidationError);
  s.points = 5;
  s.versus = s.problem.objective;
  EXPECT_THROW(s.validate(), ValidationError);
  s.versus = CaseOutput::kStabilityMargin;
  s.versus_scenario = "nowhere";
  try {
    s.validate();
    FAIL() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("pareto.versus_scenario"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wheelset::optimiser
