// The design problem itself (its validation, the reference problem), apart from its solve
// (design_optimisation.cpp, Ipopt): code that only checks a problem, such as the server's
// request validation and the job worker of studies and fits, then does not link Ipopt.
#include <cmath>

#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/design_optimisation.hpp"

namespace wheelset::optimiser {

CaseOutput timeDomainCounterpart(CaseOutput o) {
  switch (o) {
    case CaseOutput::kTractionForceRms: return CaseOutput::kTractionForceRmsTime;
    case CaseOutput::kMotorTorqueRms: return CaseOutput::kMotorTorqueRmsTime;
    case CaseOutput::kFrictionWheel1Rms: return CaseOutput::kFrictionWheel1RmsTime;
    case CaseOutput::kFrictionWheel2Rms: return CaseOutput::kFrictionWheel2RmsTime;
    case CaseOutput::kCouplingTorqueRms: return CaseOutput::kCouplingTorqueRmsTime;
    default: return o;
  }
}

void DesignProblem::validate() const {
  require(!scenarios.empty(), "design.scenarios", 0.0, "at least one scenario");
  require(!variables.empty(), "design.variables", 0.0, "at least one design variable");
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    scenarios[k].analysis_case.validate();
    requireNonNegative(indexedField("design.scenarios", k) + ".weight", scenarios[k].weight);
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const DesignVariable& v = variables[i];
    const std::string f = indexedField("design.variables", i);
    requireFinite(f + ".lower", v.lower);
    requireFinite(f + ".upper", v.upper);
    require(v.lower < v.upper, f + ".lower", v.lower, f + ".lower < " + f + ".upper (= " + formatValue(v.upper) + ")");
    if (v.start) requireInClosedRange(f + ".start", *v.start, v.lower, v.upper);
    AnalysisCase probe = scenarios.front().analysis_case;
    probe.set(v.name, v.lower);  // a case field or a parameter key
  }
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const std::string f = indexedField("design.constraints", i);
    require(!(std::isnan(constraints[i].lower) || std::isnan(constraints[i].upper)), f, NAN, f + " bounds are not NaN");
    require(constraints[i].lower <= constraints[i].upper, f + ".lower", constraints[i].lower, f + ".lower <= upper");
    if (constraints[i].scenario.empty()) continue;
    std::string names;
    bool found = false;
    for (const auto& s : scenarios) {
      found = found || s.name == constraints[i].scenario;
      names += (names.empty() ? "" : ", ") + s.name;
    }
    if (!found)
      throw ValidationError(f + ".scenario", "'" + constraints[i].scenario + "'", "the name of a scenario: " + names);
  }
  require(!objectiveScenarios().empty(), "design.scenarios", 0.0, "at least one scenario in the objective");
}

std::vector<std::size_t> DesignProblem::objectiveScenarios() const {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < scenarios.size(); ++k)
    if (scenarios[k].in_objective) out.push_back(k);
  return out;
}

std::vector<DesignProblem::BoundAt> DesignProblem::expandedConstraints() const {
  std::vector<BoundAt> out;
  for (std::size_t b = 0; b < constraints.size(); ++b)
    for (std::size_t s = 0; s < scenarios.size(); ++s)
      if (constraints[b].scenario.empty() || constraints[b].scenario == scenarios[s].name) out.push_back({b, s});
  return out;
}

std::string DesignProblem::constraintName(const BoundAt& c) const {
  return std::string(info(constraints[c.bound].output).name) + " @ " + scenarios[c.scenario].name;
}

DesignProblem DesignProblem::reference(const AnalysisCase& base) {
  DesignProblem p;
  for (const PadPreset pads : {PadPreset::kRigid, PadPreset::kElastic}) {
    Scenario s;
    s.name = pads == PadPreset::kRigid ? kRigidScenario : kElasticScenario;
    s.analysis_case = base;
    s.analysis_case.pads = pads;
    s.analysis_case.operating_point = OperatingPointKind::kAdhesionLimit;
    s.analysis_case.creepage_ratio.reset();
    s.analysis_case.speed_m_s.reset();
    p.scenarios.push_back(s);
  }
  Scenario descending;
  descending.name = kDescendingScenario;
  descending.in_objective = false;
  descending.analysis_case = base;
  descending.analysis_case.operating_point = OperatingPointKind::kCreepageRatio;
  descending.analysis_case.creepage_ratio = kReferenceDescendingCreepageRatio;
  descending.analysis_case.speed_m_s.reset();
  // The reference mu_s: the adhesion-limit case's (the mu_s at which the limit carries the
  // nominal torque), unless the base case sets one. The stationary balance involves none of the
  // design variables, so it is one number for the whole problem.
  if (!base.static_friction) {
    CaseEvaluator evaluator;
    descending.analysis_case.static_friction =
        evaluator.evaluate(p.scenarios.front().analysis_case, {CaseOutput::kStaticFriction}).values.at(info(CaseOutput::kStaticFriction).name);
  }
  p.scenarios.push_back(descending);
  const double l = parameterTable(base).entry("axle.length").value;
  p.variables = {{"guidance_stiffness_n_m", 5e6, 60e6, std::nullopt},
                 {"coupling_damping_degree", 0.01, 0.5, std::nullopt},
                 {"crown_position_m", l / 4, l / 2, std::nullopt}};
  OutputBound margin;
  margin.output = CaseOutput::kStabilityMargin;
  margin.upper = kReferenceMarginLimit;
  margin.scenario = kDescendingScenario;
  OutputBound deflection;
  deflection.output = CaseOutput::kStaticGuidanceDeflection;
  deflection.upper = kReferenceDeflectionLimit;
  deflection.scenario = kRigidScenario;
  p.constraints = {margin, deflection};
  return p;
}

}  // namespace wheelset::optimiser
