// The named outputs coexistence_margin, coexistence_margin_coupling and coexistence_margin_guidance
// (case_evaluation.hpp, cost class "bifurcation (continuation)"): through the case evaluator they
// are exactly coexistenceMargin() of the case (bifurcation.hpp), on the reference descending
// regime (both Hopf points supercritical: positive) and inside the coexistence band of a
// subcritical guidance Hopf point at creepage ratio 5 (negative); one computation serves the
// three; the default case (adhesion limit) has no Hopf point in [0, 0.5]; they are parsed by
// name and priced by the work estimate.

#include <gtest/gtest.h>

#include <cmath>
#include <future>

#include "descending_case.hpp"
#include "wheelset/case/bifurcation.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/work_estimate.hpp"

namespace wheelset {
namespace {

AnalysisCase descending() { return referenceDescendingCase(); }

const std::vector<CaseOutput> kAll = {CaseOutput::kCoexistenceMargin, CaseOutput::kCoexistenceMarginCoupling,
                                      CaseOutput::kCoexistenceMarginGuidance};

// The set's damping degrees (zeta_a, zeta_y).
constexpr double kSetDegree = 0.1;
// Its Hopf points in each degree (descending_case.hpp).
constexpr double kCouplingHopf = kDescendingCouplingHopf, kGuidanceHopf = kDescendingGuidanceHopf,
                 kHopfTol = kDescendingHopfTol;

TEST(CoexistenceOutput, IsCoexistenceMarginOfTheCaseOnTheDescendingRegime) {
  const AnalysisCase c = descending();
  CaseEvaluator ev;
  const CaseEvaluation e = ev.evaluate(c, kAll);
  const CoexistenceMargin m = coexistenceMargin(c);  // the second route: the library directly
  EXPECT_EQ(e.values.at("coexistence_margin"), m.margin);
  EXPECT_EQ(e.values.at("coexistence_margin_coupling"), m.coupling.margin);
  EXPECT_EQ(e.values.at("coexistence_margin_guidance"), m.guidance.margin);
  // Both Hopf points supercritical: no fold, the margin is the degree above the Hopf point, the
  // guidance's the smaller.
  EXPECT_LT(m.coupling.first_lyapunov, 0);
  EXPECT_LT(m.guidance.first_lyapunov, 0);
  EXPECT_EQ(m.coupling.fold_degree, -1);
  EXPECT_EQ(m.guidance.fold_degree, -1);
  EXPECT_NEAR(e.values.at("coexistence_margin_coupling"), kSetDegree - kCouplingHopf, kHopfTol);
  EXPECT_NEAR(e.values.at("coexistence_margin_guidance"), kSetDegree - kGuidanceHopf, kHopfTol);
  EXPECT_EQ(e.values.at("coexistence_margin"), e.values.at("coexistence_margin_guidance"));
  EXPECT_GT(e.values.at("coexistence_margin"), 0);  // any disturbance decays
  // The class evaluates no eigenvalue table, loads or forced response of the case.
  EXPECT_FALSE(e.stability.has_value());
  EXPECT_FALSE(e.linear.has_value());
  EXPECT_FALSE(e.time.has_value());
  EXPECT_EQ(ev.verticalComputations(), 0);
}

TEST(CoexistenceOutput, OneOutputAloneIsTheSameAsAmongTheThree) {
  const AnalysisCase c = descending();
  CaseEvaluator ev;
  const double all = ev.evaluate(c, kAll).values.at("coexistence_margin_coupling");
  const CaseEvaluation alone = ev.evaluate(c, {CaseOutput::kCoexistenceMarginCoupling});
  EXPECT_EQ(alone.values.size(), 1u);
  EXPECT_EQ(alone.values.at("coexistence_margin_coupling"), all);
}

TEST(CoexistenceOutput, IsNegativeInsideTheCoexistenceBandOfASubcriticalHopfPoint) {
  // At creepage ratio 5 the guidance Hopf point is subcritical: the unstable cycles born at
  // 0.011750 fold back at 0.011926 into stable stick-slip cycles. At zeta_y 0.0119, between the
  // two, the regime is stable but a large disturbance ends on a cycle: a margin of about -2.6e-5.
  // A cycle branch continued: seconds.
  constexpr double kGuidanceDegree = 0.0119;
  constexpr double kBandLow = 0.011749, kBandHigh = 0.011926, kBandTol = 1e-6;
  AnalysisCase c = descending();
  c.creepage_ratio = 5.0;
  c.guidance_damping_degree = kGuidanceDegree;
  // The two routes side by side (each continues the cycle branch: seconds).
  auto direct = std::async(std::launch::async, [&] { return coexistenceMargin(c); });
  CaseEvaluator ev;
  const CaseEvaluation e = ev.evaluate(c, kAll);
  const CoexistenceMargin m = direct.get();
  EXPECT_EQ(e.values.at("coexistence_margin"), m.margin);
  EXPECT_EQ(e.values.at("coexistence_margin_coupling"), m.coupling.margin);
  EXPECT_EQ(e.values.at("coexistence_margin_guidance"), m.guidance.margin);
  EXPECT_GT(m.guidance.first_lyapunov, 0);
  EXPECT_NEAR(m.guidance.hopf_degree, kBandLow, kBandTol);
  EXPECT_NEAR(m.guidance.fold_degree, kBandHigh, kBandTol);
  EXPECT_LT(m.guidance.hopf_degree, kGuidanceDegree);  // the regime itself is stable...
  EXPECT_LT(e.values.at("coexistence_margin"), 0);     // ...but not against every disturbance
  EXPECT_NEAR(e.values.at("coexistence_margin"), kGuidanceDegree - kBandHigh, kBandTol);
  EXPECT_EQ(e.values.at("coexistence_margin"), e.values.at("coexistence_margin_guidance"));
  EXPECT_GT(e.values.at("coexistence_margin_coupling"), 0);
}

TEST(CoexistenceOutput, TheAdhesionLimitHasNoHopfPointAndKeepsItsDegrees) {
  // The default case sits at the adhesion limit, where the creep curve's slope vanishes: no
  // negative damping, no Hopf point in [0, 0.5], a stable regime: each margin is the degree itself.
  CaseEvaluator ev;
  const CaseEvaluation e = ev.evaluate(AnalysisCase{}, kAll);
  const CoexistenceMargin m = coexistenceMargin(AnalysisCase{});
  EXPECT_EQ(m.coupling.hopf_degree, -1);
  EXPECT_EQ(m.guidance.hopf_degree, -1);
  EXPECT_EQ(e.values.at("coexistence_margin_coupling"), kSetDegree);
  EXPECT_EQ(e.values.at("coexistence_margin_guidance"), kSetDegree);
  EXPECT_EQ(e.values.at("coexistence_margin"), kSetDegree);
}

TEST(CoexistenceOutput, IsANamedOutputOfItsOwnCostClass) {
  for (CaseOutput o : kAll) {
    const CaseOutputInfo& i = info(o);
    SCOPED_TRACE(i.name);
    EXPECT_EQ(parseCaseOutput(i.name), o);
    EXPECT_STREQ(i.unit, "1");
    EXPECT_EQ(i.cost, OutputCost::kBifurcation);
  }
  EXPECT_STREQ(info(CaseOutput::kCoexistenceMargin).name, "coexistence_margin");
  EXPECT_STREQ(info(OutputCost::kBifurcation).name, "bifurcation (continuation)");
  // Appended: the indices of the earlier outputs do not move.
  EXPECT_EQ(static_cast<int>(CaseOutput::kCoexistenceMargin), 29);
  EXPECT_EQ(kCaseOutputCount, 32);
  // The costliest class, listed last.
  EXPECT_EQ(&outputCosts().back(), &info(OutputCost::kBifurcation));
}

TEST(CoexistenceOutput, TheWorkEstimatePricesACycleBranchAndNoLoads) {
  // One cycle branch priced (the subcritical case: about 9 s measured); no load lines: the
  // spacing does not matter.
  constexpr double kLowest_s = 3.0, kHighest_s = 30.0;
  const WorkEstimate e = estimateEvaluation(AnalysisCase{}, {CaseOutput::kCoexistenceMargin});
  EXPECT_GT(e.cpu_seconds, kLowest_s);
  EXPECT_LT(e.cpu_seconds, kHighest_s);
  AnalysisCase fine;
  fine.line_spacing_hz = 0.025;
  EXPECT_DOUBLE_EQ(estimateEvaluation(fine, kAll).cpu_seconds, estimateEvaluation(AnalysisCase{}, kAll).cpu_seconds);
  EXPECT_NE(e.driver.find("coexistence_margin"), std::string::npos) << e.driver;
  // The three share the one computation.
  EXPECT_DOUBLE_EQ(estimateEvaluation(AnalysisCase{}, kAll).cpu_seconds, e.cpu_seconds);
}

}  // namespace
}  // namespace wheelset
