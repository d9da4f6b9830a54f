#include "wheelset/optimiser/design_optimisation.hpp"

#include <algorithm>
#include <cmath>

#include "design_model.hpp"
#include "design_sensitivity.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

// A design point from the compare table: the objective per objective scenario, linearised and
// (when re-checked) in the time domain.
DesignPoint pointOf(const DesignProblem& p, const detail::DesignModel& m, const std::vector<double>& x,
                    const std::vector<ScenarioOutputs>& table, bool optimum_side, bool time_recheck) {
  DesignPoint d;
  for (std::size_t i = 0; i < x.size(); ++i) d.variables[p.variables[i].name] = x[i];
  const std::string lin = info(p.objective).name, time = info(timeDomainCounterpart(p.objective)).name;
  std::vector<double> t;
  for (std::size_t s : p.objectiveScenarios()) {
    const ScenarioOutputs& so = table[s];
    const auto& values = optimum_side ? so.optimum : so.reference;
    const auto& errors = optimum_side ? so.optimum_errors : so.reference_errors;
    const auto it = values.find(lin);
    if (it == values.end())
      throw ValidationError("design.point", p.scenarios[s].name,
                            "the design evaluates: " + (errors.count(lin) ? errors.at(lin) : "no " + lin));
    d.scenario_objectives.push_back(it->second);
    const auto ti = values.find(time);
    if (time_recheck && time != lin && ti != values.end()) t.push_back(ti->second);
  }
  d.objective = m.aggregate(d.scenario_objectives);
  if (!t.empty() && t.size() == d.scenario_objectives.size()) d.objective_time = m.aggregate(t);
  return d;
}

}  // namespace

DesignResult optimiseDesign(const DesignProblem& p, const DesignOptions& o) {
  p.validate();
  requireNonNegative("design.relative_tolerance", o.relative_tolerance);
  detail::DesignModel model(p, o.threads);
  NlpProblem nlp;
  const AnalysisCase& first = p.scenarios.front().analysis_case;
  for (const auto& v : p.variables) {
    const double start = v.start ? *v.start : std::clamp(first.get(v.name), v.lower, v.upper);
    nlp.variables.push_back({v.name, v.lower, v.upper, start});
  }
  for (std::size_t i = 0; i < model.constraints().size(); ++i) {
    const auto& c = model.constraints()[i];
    nlp.constraints.push_back({p.constraintName(c), p.constraints[c.bound].lower / model.constraintScale(i),
                               p.constraints[c.bound].upper / model.constraintScale(i)});
  }
  const std::vector<std::size_t> in_objective = p.objectiveScenarios();
  nlp.scenarios = in_objective.size();
  nlp.aggregation = p.aggregation;
  if (p.aggregation == Aggregation::kWeightedMean)
    for (std::size_t s : in_objective) nlp.weights.push_back(p.scenarios[s].weight);
  nlp.evaluate = [&](const std::vector<std::vector<double>>& points) { return model.evaluate(points); };

  DesignResult out;
  std::vector<double> x_ref;
  for (const auto& v : nlp.variables) x_ref.push_back(v.start);
  // The tolerance relative to the reference design's objective.
  const std::vector<PointValues> ref = model.evaluate({x_ref});
  if (!ref.front().ok) throw ValidationError("design.reference", "the base cases' design", "evaluates: " + ref.front().error);
  NlpOptions nlp_options = o.nlp;
  const double scale = std::abs(model.aggregate(ref.front().objectives));
  if (o.relative_tolerance > 0 && scale > 0) nlp_options.tolerance = o.relative_tolerance * scale;
  const NlpResult r = minimise(nlp, nlp_options);
  out.status = r.status;
  out.message = r.message;
  out.iterations = r.iterations;
  out.history = r.history;
  if (r.evaluated && r.status != NlpStatus::kCancelled && o.report) {
    out.outputs = detail::compareOutputs(model, r.x, x_ref, o.time_recheck);
    out.optimum = pointOf(p, model, r.x, out.outputs, true, o.time_recheck);
    out.reference = pointOf(p, model, x_ref, out.outputs, false, o.time_recheck);
    detail::analyseOptimum(model, r.x, x_ref, nlp_options, out);
  } else {
    // Stopped (or never evaluated, or no report asked): the point as the solver last evaluated
    // it (linearised), no re-check and no report (new evaluations are what a cancel stops).
    for (std::size_t i = 0; i < x_ref.size(); ++i) out.reference.variables[p.variables[i].name] = x_ref[i];
    out.reference.scenario_objectives = ref.front().objectives;
    out.reference.objective = model.aggregate(ref.front().objectives);
    if (r.evaluated) {
      for (std::size_t i = 0; i < r.x.size(); ++i) out.optimum.variables[p.variables[i].name] = r.x[i];
      out.optimum.objective = r.objective;
      out.optimum.scenario_objectives = r.objectives;
    }
  }
  out.evaluations = model.caseEvaluations();
  return out;
}

}  // namespace wheelset::optimiser
