// Linearised outputs about an unstable stationary regime (case_evaluation.hpp,
// unstableRegimeWarning): they describe no steady state, so the evaluator and the forced
// analysis say so, and report the same numbers as before.
//  - Elastic pads, creepage ratio 1.5, coupling damping degree 0.01 (stability margin +1.43 1/s,
//    a limit cycle in the time domain): one warning naming the margin, the rule and what to use
//    instead; the margin the frequency response carries is linearStability's, bit for bit.
//  - The adhesion-limit reference case (stable, margin -10.4 1/s): no warning.
//  - The values: as before the warning existed (pinned), and the same with or without
//    stability_margin_per_s requested beside them.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_evaluation.hpp"

namespace wheelset {
namespace {

// The same operations as when the values were pinned (this build, before the warning): only a
// different compiler's or libm's round-off may move them.
constexpr double kPinnedRel = 1e-12;

AnalysisCase unstableCase() {
  AnalysisCase c;
  c.pads = PadPreset::kElastic;
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = 1.5;
  c.coupling_damping_degree = 0.01;
  return c;
}

AnalysisCase stableReferenceCase() {
  AnalysisCase c;  // the adhesion limit, damping degrees 0.1
  c.pads = PadPreset::kElastic;
  return c;
}

const std::vector<CaseOutput> kLinear = {CaseOutput::kTractionForceRms, CaseOutput::kCouplingTorqueRms};

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void expectNear(double value, double pinned, const char* what) {
  EXPECT_NEAR(value, pinned, kPinnedRel * std::abs(pinned)) << what;
}

TEST(UnstableRegimeWarning, UnstableRegimeWarnsWithTheMargin) {
  std::vector<CaseOutput> outputs = kLinear;
  outputs.push_back(CaseOutput::kStabilityMargin);
  CaseEvaluator ev;
  const CaseEvaluation e = ev.evaluate(unstableCase(), outputs);
  const double margin = e.values.at("stability_margin_per_s");
  EXPECT_GT(margin, 0);
  ASSERT_TRUE(e.linear.has_value());
  ASSERT_TRUE(e.stability.has_value());
  // The frequency response's eigen-decomposition gives linearStability's margin exactly.
  EXPECT_EQ(e.linear->regime_max_real_part, e.stability->max_real_part);
  EXPECT_FALSE(linearOutputsDescribeSteadyState(margin));
  ASSERT_EQ(e.warnings.size(), 1u);
  const std::string& w = e.warnings[0];
  EXPECT_TRUE(contains(w, "stability_margin_per_s = +1.43 1/s")) << w;
  EXPECT_TRUE(contains(w, "unstable")) << w;
  EXPECT_TRUE(contains(w, "no steady state")) << w;
  EXPECT_TRUE(contains(w, "stability_margin_per_s <= 0")) << w;
  EXPECT_TRUE(contains(w, "traction_force_rms_n, coupling_torque_rms_nm")) << w;
  EXPECT_FALSE(contains(w, "stability_margin_per_s,")) << w;  // names the linearised outputs only
  EXPECT_TRUE(contains(w, "time-domain outputs")) << w;
  EXPECT_TRUE(contains(w, "free-motion")) << w;
  EXPECT_TRUE(contains(w, "bifurcation")) << w;
  EXPECT_EQ(w, unstableRegimeWarning(margin, {"traction_force_rms_n", "coupling_torque_rms_nm"}));
}

TEST(UnstableRegimeWarning, ValuesAsBefore) {
  CaseEvaluator ev;
  const CaseEvaluation alone = ev.evaluate(unstableCase(), kLinear);
  expectNear(alone.values.at("traction_force_rms_n"), 1933.8820241366327, "traction, unstable case");
  expectNear(alone.values.at("coupling_torque_rms_nm"), 667.0653048836742, "coupling torque, unstable case");
  EXPECT_EQ(alone.warnings.size(), 1u);  // without the margin requested too
  expectNear(alone.linear->regime_max_real_part, 1.4291240701672905, "margin, unstable case");
  std::vector<CaseOutput> with_margin = kLinear;
  with_margin.push_back(CaseOutput::kStabilityMargin);
  const CaseEvaluation both = ev.evaluate(unstableCase(), with_margin);
  for (const char* name : {"traction_force_rms_n", "coupling_torque_rms_nm"})
    EXPECT_EQ(both.values.at(name), alone.values.at(name)) << name;
  expectNear(both.values.at("stability_margin_per_s"), 1.4291240701672905, "margin output");

  const CaseEvaluation stable = ev.evaluate(stableReferenceCase(), with_margin);
  expectNear(stable.values.at("traction_force_rms_n"), 926.1044044243034, "traction, reference case");
  expectNear(stable.values.at("coupling_torque_rms_nm"), 313.3515022459017, "coupling torque, reference case");
  expectNear(stable.values.at("stability_margin_per_s"), -10.449370974344248, "margin, reference case");
}

TEST(UnstableRegimeWarning, StableReferenceCaseHasNone) {
  CaseEvaluator ev;
  const CaseEvaluation e = ev.evaluate(stableReferenceCase(), kLinear);
  EXPECT_TRUE(e.warnings.empty());
  EXPECT_LT(e.linear->regime_max_real_part, 0);
  EXPECT_TRUE(linearOutputsDescribeSteadyState(e.linear->regime_max_real_part));
  EXPECT_TRUE(linearOutputsDescribeSteadyState(0.0));  // the rule: margin <= 0
  // Outputs without a linearised forced response never warn, whatever the regime.
  const CaseEvaluation margin_only = ev.evaluate(unstableCase(), {CaseOutput::kStabilityMargin});
  EXPECT_TRUE(margin_only.warnings.empty());
}

TEST(UnstableRegimeWarning, ForcedAnalysisReport) {
  const AnalysisOptions linear({{"method", "linear"}}, "--");
  const AnalysisReport r = runAnalysis(AnalysisKind::kForced, unstableCase(), linear);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind("elastic pads: the stationary regime is unstable", 0), 0u) << r.warnings[0];
  EXPECT_TRUE(contains(r.warnings[0], "+1.43 1/s")) << r.warnings[0];
  EXPECT_EQ(r.summary["linear"]["describes_steady_state"], false);
  expectNear(r.summary["linear"]["stability_margin_per_s"].get<double>(), 1.4291240701672905, "forced margin");
  expectNear(r.summary["linear"]["rms"]["traction_force"].get<double>(), 1933.8820241366327, "forced traction");
  expectNear(r.summary["outputs"]["coupling_torque_rms_nm"].get<double>(), 667.0653048836742, "forced coupling");

  const AnalysisReport s = runAnalysis(AnalysisKind::kForced, stableReferenceCase(), linear);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.summary["linear"]["describes_steady_state"], true);
  expectNear(s.summary["linear"]["rms"]["traction_force"].get<double>(), 926.1044044243034, "forced traction, reference");
}

}  // namespace
}  // namespace wheelset
