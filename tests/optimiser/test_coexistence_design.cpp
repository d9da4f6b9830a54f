// The coexistence margins (named outputs of the bifurcation cost class) in a study and in an
// optimisation: a study over the guidance damping degree gives the degree minus the guidance Hopf
// point row by row; an optimisation that minimises the margin subject to a bound on the
// guidance's ends on that bound (a known optimum), and its report at the optimum lists the
// margins only because the problem names them.

#include <gtest/gtest.h>

#include <cmath>

#include "descending_case.hpp"
#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::optimiser {
namespace {

// The reference descending regime (descending_case.hpp): both Hopf points supercritical, each
// continuation a few milliseconds.
AnalysisCase descending() { return referenceDescendingCase(); }
constexpr double kGuidanceHopf = kDescendingGuidanceHopf, kHopfTol = kDescendingHopfTol;

TEST(CoexistenceStudy, TheGuidanceMarginIsTheDegreeAboveItsHopfPoint) {
  StudySpec s;
  s.base = descending();
  s.variables = {{"guidance_damping_degree", 0.01, 0.1, 3}};
  s.outputs = {CaseOutput::kCoexistenceMargin, CaseOutput::kCoexistenceMarginGuidance};
  s.threads = 1;
  const StudyResult r = runStudy(s);
  ASSERT_EQ(r.rows.size(), 3u);
  EXPECT_EQ(r.failed, 0);
  for (const StudyRow& row : r.rows) {
    SCOPED_TRACE(row.inputs[0]);
    ASSERT_TRUE(row.outcome.ok) << row.outcome.error;
    // The regime does not depend on the damping: the Hopf point is the same in every row.
    EXPECT_NEAR(row.outcome.values.at("coexistence_margin_guidance"), row.inputs[0] - kGuidanceHopf, kHopfTol);
    EXPECT_LE(row.outcome.values.at("coexistence_margin"), row.outcome.values.at("coexistence_margin_guidance"));
  }
  // Below the Hopf point the regime is unstable: the margin is negative there only.
  EXPECT_LT(r.rows[0].outcome.values.at("coexistence_margin"), 0);
  EXPECT_GT(r.rows[1].outcome.values.at("coexistence_margin"), 0);
}

TEST(CoexistenceDesign, MinimisingTheMarginEndsOnItsBound) {
  // Minimise the design's margin over zeta_y subject to the guidance's >= 0.01: the margin is
  // zeta_y - (its Hopf point) (the coupling's, 0.088, is larger), so the optimum is the bound,
  // zeta_y = 0.016339 + 0.01, with the constraint active.
  constexpr double kBound = 0.01;
  DesignProblem p;
  p.scenarios = {{"descending", descending(), 1.0, true}};
  p.variables = {{"guidance_damping_degree", 0.005, 0.1, 0.1}};
  p.objective = CaseOutput::kCoexistenceMargin;
  OutputBound b;
  b.output = CaseOutput::kCoexistenceMarginGuidance;
  b.lower = kBound;
  p.constraints = {b};
  DesignOptions o;
  o.threads = 1;
  o.time_recheck = false;  // no time-domain counterpart
  const DesignResult r = optimiseDesign(p, o);
  ASSERT_TRUE(r.status == NlpStatus::kSolved || r.status == NlpStatus::kAcceptable) << r.message;
  // Ipopt's interior point ends within its tolerance of the bound (kActiveRelativeTolerance).
  constexpr double kOptimumTol = 1e-5;
  EXPECT_NEAR(r.optimum.variables.at("guidance_damping_degree"), kGuidanceHopf + kBound, kOptimumTol);
  EXPECT_NEAR(r.optimum.objective, kBound, kOptimumTol);
  ASSERT_EQ(r.constraints.size(), 1u);
  EXPECT_TRUE(r.constraints[0].active) << r.constraints[0].name;
  // The report's outputs at the optimum include the margins: the problem names them.
  ASSERT_EQ(r.outputs.size(), 1u);
  EXPECT_EQ(r.outputs[0].optimum.count("coexistence_margin_coupling"), 1u);
  EXPECT_EQ(r.outputs[0].reference.count("coexistence_margin"), 1u);
}

TEST(CoexistenceDesign, AProblemThatDoesNotNameThemLeavesThemOutOfTheReport) {
  // The report evaluates every other output at the optimum; the margins (a continuation per case,
  // seconds where a Hopf point is subcritical) only when asked for.
  DesignProblem p;
  p.scenarios = {{"descending", descending(), 1.0, true}};
  p.variables = {{"guidance_stiffness_n_m", 10e6, 40e6, 20e6}};
  p.objective = CaseOutput::kStaticGuidanceDeflection;
  DesignOptions o;
  o.threads = 1;
  o.time_recheck = false;
  const DesignResult r = optimiseDesign(p, o);
  ASSERT_EQ(r.outputs.size(), 1u);
  EXPECT_EQ(r.outputs[0].optimum.count("static_guidance_deflection_m"), 1u);
  for (const char* name : {"coexistence_margin", "coexistence_margin_coupling", "coexistence_margin_guidance"}) {
    EXPECT_EQ(r.outputs[0].optimum.count(name), 0u) << name;
    EXPECT_EQ(r.outputs[0].optimum_errors.count(name), 0u) << name;
  }
}

}  // namespace
}  // namespace wheelset::optimiser
