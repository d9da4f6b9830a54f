// The optimiser wired to the analysis cases: the batch evaluator is deterministic across
// thread counts and isolates failing cases; studies enumerate their designs; the reference
// design problem's optimum satisfies its constraints evaluated independently, is no worse than
// a constrained grid, and reports sensitivities that other routes confirm.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "wheelset/optimiser/batch_evaluation.hpp"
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

// The reference design problem at 2000 load lines, solved once for the tests below.
struct Solved {
  DesignProblem problem;
  DesignResult result;
};

const Solved& referenceSolved() {
  static const Solved s = [] {
    Solved out{DesignProblem::reference(quick(PadPreset::kRigid)), {}};
    DesignOptions o;
    o.time_recheck = false;
    out.result = optimiseDesign(out.problem, o);
    return out;
  }();
  return s;
}

const ConstraintReport& constraintOf(const DesignResult& r, CaseOutput o) {
  for (const auto& c : r.constraints)
    if (c.output == info(o).name) return c;
  throw std::logic_error("no such constraint");
}

const VariableReport& variableOf(const DesignResult& r, const std::string& name) {
  for (const auto& v : r.variable_reports)
    if (v.name == name) return v;
  throw std::logic_error("no such variable");
}

TEST(DesignOptimisation, ReferenceOptimumSatisfiesItsConstraintsEvaluatedIndependently) {
  // Ipopt's constr_viol_tol (nlp.hpp) in each output's unit, plus round-off.
  constexpr double kMarginTol = 1e-5;      // 1/s
  constexpr double kDeflectionTol = 1e-9;  // m
  const auto& [p, r] = referenceSolved();
  ASSERT_TRUE(r.status == NlpStatus::kSolved || r.status == NlpStatus::kAcceptable) << r.message;
  // A fresh evaluator on cases built here, not the optimiser's batch.
  CaseEvaluator ev;
  AnalysisCase descending = quick();
  descending.operating_point = OperatingPointKind::kCreepageRatio;
  descending.creepage_ratio = DesignProblem::kReferenceDescendingCreepageRatio;
  descending.static_friction = ev.evaluate(quick(), {CaseOutput::kStaticFriction}).values.at("static_friction");
  AnalysisCase nominal = quick(PadPreset::kRigid);
  for (auto* c : {&descending, &nominal})
    for (const auto& [k, v] : r.optimum.variables) c->set(k, v);
  const double margin = ev.evaluate(descending, {CaseOutput::kStabilityMargin}).values.at("stability_margin_per_s");
  const CaseEvaluation n = ev.evaluate(nominal, {CaseOutput::kStaticGuidanceDeflection, CaseOutput::kStaticTractionForce});
  EXPECT_LE(margin, DesignProblem::kReferenceMarginLimit + kMarginTol);
  EXPECT_LE(n.values.at("static_guidance_deflection_m"), DesignProblem::kReferenceDeflectionLimit + kDeflectionTol);
  // The deflection limit is active, so k_y is its closed form T / (2 x 3 mm).
  constexpr double kStiffnessRelTol = 1e-6;  // the active-set tolerance of Ipopt's end point
  const double k_closed = n.values.at("static_traction_force_n") / (2 * DesignProblem::kReferenceDeflectionLimit);
  EXPECT_NEAR(r.optimum.variables.at("guidance_stiffness_n_m"), k_closed, kStiffnessRelTol * k_closed);
  EXPECT_TRUE(constraintOf(r, CaseOutput::kStaticGuidanceDeflection).active);
  // The reference design is feasible and worse.
  EXPECT_LT(r.optimum.objective, r.reference.objective);
  for (const auto& c : r.constraints) EXPECT_GE(c.reference_slack, 0) << c.name;
}

TEST(DesignOptimisation, ReferenceOptimumIsNoWorseThanAConstrainedGrid) {
  // The best feasible point of a 9 x 9 x 9 grid of the same problem, plus 0.5 %.
  constexpr double kGridMargin = 5e-3;
  constexpr int kLevels = 9;
  const auto& [p, r] = referenceSolved();
  std::vector<AnalysisCase> cases;
  std::vector<std::vector<CaseOutput>> outputs;
  std::vector<std::vector<double>> points;
  for (int i = 0; i < kLevels; ++i)
    for (int j = 0; j < kLevels; ++j)
      for (int k = 0; k < kLevels; ++k) {
        const int idx[3] = {i, j, k};
        std::vector<double> x;
        for (int v = 0; v < 3; ++v)
          x.push_back(p.variables[v].lower + (p.variables[v].upper - p.variables[v].lower) * idx[v] / (kLevels - 1));
        points.push_back(x);
        for (const auto& s : p.scenarios) {
          AnalysisCase c = s.analysis_case;
          for (int v = 0; v < 3; ++v) c.set(p.variables[v].name, x[v]);
          cases.push_back(c);
          outputs.push_back({CaseOutput::kTractionForceRms, CaseOutput::kStabilityMargin, CaseOutput::kStaticGuidanceDeflection});
        }
      }
  const auto res = evaluateBatchEach(cases, outputs);
  double best = INFINITY;
  int feasible = 0;
  for (std::size_t q = 0; q < points.size(); ++q) {
    const auto& rigid = res[3 * q], &elastic = res[3 * q + 1], &desc = res[3 * q + 2];
    if (!rigid.ok || !elastic.ok || !desc.ok) continue;
    if (desc.values.at("stability_margin_per_s") > DesignProblem::kReferenceMarginLimit) continue;
    if (rigid.values.at("static_guidance_deflection_m") > DesignProblem::kReferenceDeflectionLimit) continue;
    ++feasible;
    best = std::min(best, 0.5 * (rigid.values.at("traction_force_rms_n") + elastic.values.at("traction_force_rms_n")));
  }
  std::cout << "optimum " << r.optimum.objective << " N (reference " << r.reference.objective << " N), constrained grid "
            << best << " N over " << feasible << " feasible points; k_y " << r.optimum.variables.at("guidance_stiffness_n_m")
            << ", zeta_a " << r.optimum.variables.at("coupling_damping_degree") << ", b "
            << r.optimum.variables.at("crown_position_m") << ", " << r.evaluations << " evaluations\n";
  ASSERT_GT(feasible, 0);
  EXPECT_LE(r.optimum.objective, best * (1 + kGridMargin));
}

TEST(DesignOptimisation, DeflectionSensitivityEqualsTheReSolvedOptimumsSlopeAndTheChainRule) {
  // Three routes to d(optimal RMS)/d(deflection limit): the least-squares multiplier of the
  // report; the optimum re-solved at the limit +- 0.1 mm (central difference); and the chain
  // rule through the pinned stiffness, dF/dk_y x dk_y/d(limit) with k_y = T / (2 limit).
  constexpr double kReSolveRelTol = 0.02;  // Ipopt's tolerance (1e-3 N) over the 0.4 N the step moves
  constexpr double kChainRelTol = 1e-3;    // the same finite-difference gradients, another formula
  constexpr double kStep = 1e-5;  // m: 0.3 % of the limit; the RMS curves strongly in k_y here
  const auto& [p, r] = referenceSolved();
  const ConstraintReport& d = constraintOf(r, CaseOutput::kStaticGuidanceDeflection);
  ASSERT_TRUE(d.active);
  double at[2];
  for (int side = 0; side < 2; ++side) {
    DesignProblem q = p;
    for (auto& c : q.constraints)
      if (c.output == CaseOutput::kStaticGuidanceDeflection) c.upper += side ? kStep : -kStep;
    DesignOptions o;
    o.time_recheck = false;
    at[side] = optimiseDesign(q, o).optimum.objective;
  }
  const double slope = (at[1] - at[0]) / (2 * kStep);
  EXPECT_NEAR(d.sensitivity, slope, kReSolveRelTol * std::abs(slope));
  const VariableReport& k = variableOf(r, "guidance_stiffness_n_m");
  const double limit = DesignProblem::kReferenceDeflectionLimit;
  const double chain = k.gradient * (-k.value / limit);  // dk/dlimit = -T/(2 limit^2) = -k/limit
  EXPECT_NEAR(d.sensitivity, chain, kChainRelTol * std::abs(chain));
  EXPECT_LT(d.sensitivity, 0);  // a softer guidance allowed lowers the RMS
  EXPECT_LT(r.kkt_residual, 1e-3);  // the active set explains the gradient
}

TEST(DesignOptimisation, CouplingDampingIsAFlatDirectionAtTheAdhesionLimitAndTheReportSaysSo) {
  // dF/ds = 0 at the adhesion limit: the coupling damping barely reaches the traction force.
  const auto& [p, r] = referenceSolved();
  const VariableReport& z = variableOf(r, "coupling_damping_degree");
  EXPECT_TRUE(z.flat);
  EXPECT_LT(z.objective_variation, kFlatRelativeVariation * r.optimum.objective);
  // The stiffness is not flat: it carries the trade-off.
  EXPECT_FALSE(variableOf(r, "guidance_stiffness_n_m").flat);
  // What ends each feasible interval is named.
  for (const auto& v : r.variable_reports) {
    EXPECT_FALSE(v.limited_below_by.empty()) << v.name;
    EXPECT_FALSE(v.limited_above_by.empty()) << v.name;
    EXPECT_LE(v.feasible_lower, v.value);
    EXPECT_GE(v.feasible_upper, v.value);
  }
  // Every output of every scenario at both designs.
  ASSERT_EQ(r.outputs.size(), p.scenarios.size());
  for (const auto& s : r.outputs) EXPECT_GE(s.optimum.size() + s.optimum_errors.size(), 18u) << s.scenario;
}

TEST(DesignProblemValidation, AConstraintAtAnUnknownScenarioIsRejectedByName) {
  DesignProblem p = DesignProblem::reference(quick());
  p.constraints[0].scenario = "no-such-scenario";
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("design.constraints[0].scenario"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("descending-branch"), std::string::npos) << e.what();
  }
  for (auto& s : p.scenarios) s.in_objective = false;
  p.constraints[0].scenario = "";
  EXPECT_THROW(p.validate(), ValidationError);  // nothing left to minimise
}

}  // namespace
}  // namespace wheelset::optimiser
