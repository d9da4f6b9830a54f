// The design problem itself (its validation, the reference problem), apart from its solve
// (design_optimisation.cpp, Ipopt): code that only checks a problem, such as the server's
// request validation and the job worker of studies and fits, then does not link Ipopt.
#include <cmath>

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
  }
}

DesignProblem DesignProblem::reference() {
  DesignProblem p;
  Scenario s;
  s.name = "adhesion limit, elastic pads";
  s.analysis_case.pads = PadPreset::kElastic;
  p.scenarios.push_back(s);
  const double l = ParameterTable::reference().entry("axle.length").value;
  p.variables = {{"guidance_stiffness_n_m", 5e6, 60e6, std::nullopt},
                 {"coupling_damping_degree", 0.01, 0.5, std::nullopt},
                 {"crown_position_m", l / 4, l / 2, std::nullopt}};
  return p;
}

}  // namespace wheelset::optimiser
