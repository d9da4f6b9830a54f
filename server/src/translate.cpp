#include "translate.hpp"

#include "analysis_translate.hpp"

#include <cmath>

#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"

#include "wheelset/case/version.hpp"

namespace wheelset::server {

const std::string& modelVersion() { return wheelset::modelVersion(); }

namespace {

// An enum value as the library's JSON text; "" for UNSPECIFIED (keep the base's).
template <typename E>
std::string enumText(E value, const char* field, const std::string& message_field,
                     std::initializer_list<std::pair<E, const char*>> names) {
  if (static_cast<int>(value) == 0) return "";
  for (const auto& [v, text] : names)
    if (v == value) return text;
  throw ValidationError(message_field + "." + field, std::to_string(static_cast<int>(value)),
                        std::string(field) + " is a known enum value");
}

}  // namespace

namespace {

// "case.x" -> message_field + ".x" (the case's position in the request).
[[noreturn]] void rethrowAs(const ValidationError& e, const std::string& message_field) {
  const std::string& f = e.field();
  if (f.rfind("case", 0) == 0) throw e.renamed(message_field + f.substr(4));
  throw e.renamed(message_field + "." + f);
}

// A study or design variable: its name a numeric case field or a parameter key, its bounds
// values that field can take (a seed is an integer), each error naming the request's field.
void checkVariable(const AnalysisCase& base, const std::string& f, const std::string& name, double lower, double upper) {
  AnalysisCase probe = base;
  try {
    probe.set(name, 1.0);  // a value every field and key takes: this checks the name alone
  } catch (const ValidationError& e) {
    throw ValidationError(f + ".name", "'" + name + "'", e.rule());
  }
  for (const auto& [bound, v] : {std::pair{".lower", lower}, std::pair{".upper", upper}}) {
    try {
      probe.set(name, v);
    } catch (const ValidationError& e) {
      throw ValidationError(f + bound, formatValue(v), e.rule());
    }
  }
}

// The library names a problem's fields "study.variables[0].lower", "design.constraints[1]";
// the request names them without that prefix.
template <typename F>
void validateAs(F&& validate, const std::string& prefix) {
  try {
    validate();
  } catch (const ValidationError& e) {
    if (e.field().rfind(prefix, 0) != 0) throw;
    throw withTypedNames(e, {{prefix, ""}});
  }
}

}  // namespace

AnalysisCase toCase(const v1::AnalysisCase& m, const AnalysisCase& base, const std::string& message_field) {
  nlohmann::json j = base.toJson();
  if (m.overrides_size() > kMaxOverrides)
    throw ValidationError(message_field + ".overrides", std::to_string(m.overrides_size()) + " keys",
                          "at most " + std::to_string(kMaxOverrides) + " overrides");
  for (const auto& [key, value] : m.overrides()) j["overrides"][key] = value;
  auto setText = [&](const char* field, const std::string& text) {
    if (!text.empty()) j[field] = text;
  };
  if (m.has_wear())
    setText("wear", enumText(m.wear(), "wear", message_field,
                             {{v1::WEAR_NEW, "new"}, {v1::WEAR_HALF_WORN, "half-worn"}, {v1::WEAR_WORN, "worn"}}));
  if (m.has_pads())
    setText("pads", enumText(m.pads(), "pads", message_field, {{v1::PADS_RIGID, "rigid"}, {v1::PADS_ELASTIC, "elastic"}}));
  if (m.has_track_damping())
    setText("track_damping", enumText(m.track_damping(), "track_damping", message_field,
                                      {{v1::TRACK_DAMPING_HYSTERETIC, "hysteretic"}, {v1::TRACK_DAMPING_VISCOUS, "viscous"}}));
  if (m.has_rail_condition())
    setText("rail_condition", enumText(m.rail_condition(), "rail_condition", message_field,
                                       {{v1::RAIL_CONDITION_DRY, "dry"}, {v1::RAIL_CONDITION_WET, "wet"}}));
  if (m.has_motor())
    setText("motor", enumText(m.motor(), "motor", message_field, {{v1::MOTOR_KLOSS, "kloss"}, {v1::MOTOR_CIRCUIT, "circuit"}}));
  if (m.has_operating_point())
    setText("operating_point",
            enumText(m.operating_point(), "operating_point", message_field,
                     {{v1::OPERATING_POINT_ADHESION_LIMIT, "adhesion-limit"},
                      {v1::OPERATING_POINT_NOMINAL_TORQUE, "nominal-torque"},
                      {v1::OPERATING_POINT_CREEPAGE_RATIO, "creepage-ratio"},
                      {v1::OPERATING_POINT_SPEED, "speed"}}));
#define WHEELSET_COPY(field) \
  if (m.has_##field()) j[#field] = m.field();
  WHEELSET_COPY(crown_position_m)
  WHEELSET_COPY(vertical_undamped)
  WHEELSET_COPY(elastic_modes)
  WHEELSET_COPY(roughness_column)
  WHEELSET_COPY(roughness_level_offset_db)
  WHEELSET_COPY(seed)
  WHEELSET_COPY(equal_phases)
  WHEELSET_COPY(line_spacing_hz)
  WHEELSET_COPY(max_frequency_hz)
  WHEELSET_COPY(coupling_damping_degree)
  WHEELSET_COPY(guidance_damping_degree)
  WHEELSET_COPY(guidance_stiffness_n_m)
  WHEELSET_COPY(drive_undamped)
  WHEELSET_COPY(stator_resistance_ratio)
  WHEELSET_COPY(static_friction)
  WHEELSET_COPY(creepage_ratio)
  WHEELSET_COPY(speed_m_s)
  WHEELSET_COPY(duration_s)
  WHEELSET_COPY(transient_s)
  WHEELSET_COPY(time_step_s)
#undef WHEELSET_COPY
  try {
    AnalysisCase c = AnalysisCase::fromJson(j);  // strict reader + every rule of every field
    // The overrides must name keys of the parameter set and give values its models accept:
    // checked here, at the boundary, so that a job is not accepted to fail later.
    if (!c.overrides.empty()) validateCaseParameters(c);
    return c;
  } catch (const ValidationError& e) {
    if (message_field == "case") throw;
    rethrowAs(e, message_field);
  }
}

std::vector<CaseOutput> toOutputs(const google::protobuf::RepeatedPtrField<std::string>& names, const std::string& field) {
  require(!names.empty(), field, 0.0, field + " names at least one output (GetModelInfo lists them)");
  require(names.size() <= kMaxOutputs, field, names.size(), field + " has at most " + std::to_string(kMaxOutputs) + " outputs");
  std::vector<CaseOutput> out;
  for (int i = 0; i < names.size(); ++i) {
    const CaseOutput o = parseCaseOutput(names[i], indexedField(field, static_cast<std::size_t>(i)));
    for (CaseOutput seen : out)
      if (seen == o)
        throw ValidationError(indexedField(field, static_cast<std::size_t>(i)), "'" + names[i] + "'",
                              field + " names each output once");
    out.push_back(o);
  }
  return out;
}

EvaluationSpec toEvaluation(const v1::EvaluateRequest& r) { return {toCase(r.case_()), toOutputs(r.outputs())}; }

BatchSpec toBatch(const v1::BatchEvaluateRequest& r) {
  require(r.cases_size() >= 1 && r.cases_size() <= kMaxBatchCases, "cases", r.cases_size(),
          "1 <= number of cases <= " + std::to_string(kMaxBatchCases));
  BatchSpec b;
  b.cases.reserve(static_cast<std::size_t>(r.cases_size()));
  for (int i = 0; i < r.cases_size(); ++i)
    b.cases.push_back(toCase(r.cases(i), {}, indexedField("cases", static_cast<std::size_t>(i))));
  b.outputs = toOutputs(r.outputs());
  return b;
}

optimiser::StudySpec toStudySpec(const v1::StartStudyRequest& r) {
  optimiser::StudySpec s;
  s.base = toCase(r.base_case(), {}, "base_case");
  require(r.variables_size() >= 1 && r.variables_size() <= kMaxStudyVariables, "variables", r.variables_size(),
          "1 <= number of variables <= " + std::to_string(kMaxStudyVariables));
  for (int i = 0; i < r.variables_size(); ++i) {
    const auto& v = r.variables(i);
    optimiser::StudyVariable sv;
    sv.name = v.name();
    sv.lower = v.lower();
    sv.upper = v.upper();
    sv.levels = v.levels() == 0 ? 5 : v.levels();
    checkVariable(s.base, indexedField("variables", static_cast<std::size_t>(i)), sv.name, sv.lower, sv.upper);
    s.variables.push_back(sv);
  }
  s.outputs = toOutputs(r.outputs());
  if (r.has_design()) {
    switch (r.design()) {
      case v1::STUDY_DESIGN_UNSPECIFIED:
      case v1::STUDY_DESIGN_GRID: s.design = optimiser::StudyDesign::kGrid; break;
      case v1::STUDY_DESIGN_LATIN_HYPERCUBE: s.design = optimiser::StudyDesign::kLatinHypercube; break;
      default: throw ValidationError("design", std::to_string(r.design()), "design is a known StudyDesign");
    }
  }
  if (r.has_samples()) s.samples = r.samples();
  if (r.has_seed()) s.seed = r.seed();
  double cases = 1;  // before validate(): its own, larger limit names no field of the request
  if (s.design == optimiser::StudyDesign::kGrid)
    for (const auto& v : s.variables) cases *= v.levels;
  else
    cases = s.samples;
  require(cases <= kMaxStudyCases, "variables", cases,
          "a study has at most " + std::to_string(kMaxStudyCases) + " cases (levels multiplied, or samples)");
  validateAs([&] { s.validate(); }, "study.");
  return s;
}

optimiser::DesignProblem toDesignProblem(const v1::StartOptimisationRequest& r) {
  // The reference problem over the changes (its pads and operating points are the scenarios').
  optimiser::DesignProblem p = optimiser::DesignProblem::reference(
      toCase(r.reference_case_changes(), AnalysisCase{}, "reference_case_changes"));
  if (r.scenarios_size() > 0) {
    p.constraints.clear();  // the reference's hold at the reference's scenarios
    require(r.scenarios_size() <= kMaxScenarios, "scenarios", r.scenarios_size(),
            "at most " + std::to_string(kMaxScenarios) + " scenarios");
    p.scenarios.clear();
    for (int i = 0; i < r.scenarios_size(); ++i) {
      const auto& s = r.scenarios(i);
      const std::string f = indexedField("scenarios", static_cast<std::size_t>(i));
      optimiser::Scenario sc;
      sc.name = s.name().empty() ? "scenario " + std::to_string(i + 1) : s.name();
      sc.analysis_case = toCase(s.case_(), {}, f + ".case");
      if (s.has_weight()) {
        requireNonNegative(f + ".weight", s.weight());
        sc.weight = s.weight();
      }
      if (s.has_in_objective()) sc.in_objective = s.in_objective();
      p.scenarios.push_back(sc);
    }
  }
  if (r.variables_size() > 0) {
    require(r.variables_size() <= kMaxDesignVariables, "variables", r.variables_size(),
            "at most " + std::to_string(kMaxDesignVariables) + " design variables");
    p.variables.clear();
    for (int i = 0; i < r.variables_size(); ++i) {
      const auto& v = r.variables(i);
      checkVariable(p.scenarios.front().analysis_case, indexedField("variables", static_cast<std::size_t>(i)), v.name(),
                    v.lower(), v.upper());
      optimiser::DesignVariable dv;
      dv.name = v.name();
      dv.lower = v.lower();
      dv.upper = v.upper();
      if (v.has_start()) dv.start = v.start();
      p.variables.push_back(dv);
    }
  }
  if (!r.objective().empty()) p.objective = parseCaseOutput(r.objective(), "objective");
  if (r.has_aggregation()) {
    switch (r.aggregation()) {
      case v1::AGGREGATION_UNSPECIFIED: break;
      case v1::AGGREGATION_WEIGHTED_MEAN: p.aggregation = optimiser::Aggregation::kWeightedMean; break;
      case v1::AGGREGATION_WORST_CASE: p.aggregation = optimiser::Aggregation::kWorstCase; break;
      default: throw ValidationError("aggregation", std::to_string(r.aggregation()), "aggregation is a known Aggregation");
    }
  }
  require(r.constraints_size() <= kMaxConstraints, "constraints", r.constraints_size(),
          "at most " + std::to_string(kMaxConstraints) + " constraints");
  // The request's bounds first, so that the library's "design.constraints[i]" is the request's
  // "constraints[i]"; the reference problem's (no scenarios given) after them.
  const std::vector<optimiser::OutputBound> reference_bounds = std::move(p.constraints);
  p.constraints.clear();
  for (int i = 0; i < r.constraints_size(); ++i) {
    const auto& c = r.constraints(i);
    const std::string f = indexedField("constraints", static_cast<std::size_t>(i));
    optimiser::OutputBound b;
    b.output = parseCaseOutput(c.output(), f + ".output");
    require(c.has_lower() || c.has_upper(), f, 0.0, f + " has a lower or an upper bound");
    if (c.has_lower()) b.lower = c.lower();
    if (c.has_upper()) b.upper = c.upper();
    b.scenario = c.scenario();
    p.constraints.push_back(b);
  }
  p.constraints.insert(p.constraints.end(), reference_bounds.begin(), reference_bounds.end());
  validateAs([&] { p.validate(); }, "design.");
  return p;
}

optimiser::ParetoSpec toParetoSpec(const v1::StartOptimisationRequest& r) {
  optimiser::ParetoSpec s;
  s.problem = toDesignProblem(r);
  s.versus = parseCaseOutput(r.pareto().versus().empty() ? "stability_margin_per_s" : r.pareto().versus(), "pareto.versus");
  s.versus_scenario = r.pareto().versus_scenario();
  if (r.pareto().has_points()) s.points = r.pareto().points();
  s.validate();  // names pareto.<field>, as the request does
  return s;
}

optimiser::DesignOptions toDesignOptions(const v1::StartOptimisationRequest& r) {
  optimiser::DesignOptions o;
  if (r.has_max_iterations()) o.nlp.max_iterations = r.max_iterations();
  if (r.has_tolerance()) {
    requirePositive("tolerance", r.tolerance());
    o.relative_tolerance = r.tolerance();
  }
  if (r.has_starts()) o.nlp.starts = r.starts();
  if (r.has_seed()) o.nlp.seed = r.seed();
  if (r.has_time_recheck()) o.time_recheck = r.time_recheck();
  o.nlp.validate();
  return o;
}

ForcedSpec toForcedSpec(const v1::StartForcedRequest& r) {
  ForcedSpec s;
  s.analysis_case = toCase(r.case_());
  if (r.outputs_size() == 0)
    s.outputs = {CaseOutput::kTractionForceRmsTime, CaseOutput::kMotorTorqueRmsTime, CaseOutput::kFrictionWheel1RmsTime,
                 CaseOutput::kFrictionWheel2RmsTime};
  else
    s.outputs = toOutputs(r.outputs());
  return s;
}

}  // namespace wheelset::server
