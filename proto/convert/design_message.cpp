#include "design_message.hpp"

#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::proto {

namespace {

void toMessage(const optimiser::DesignPoint& p, v1::DesignPoint* out) {
  for (const auto& [k, v] : p.variables) (*out->mutable_variables())[k] = v;
  out->set_objective(p.objective);
  out->set_objective_time(p.objective_time);
  for (double f : p.scenario_objectives) out->add_scenario_objectives(f);
}

optimiser::DesignPoint fromMessage(const v1::DesignPoint& m) {
  optimiser::DesignPoint d;
  for (const auto& [k, v] : m.variables()) d.variables[k] = v;
  d.objective = m.objective();
  d.objective_time = m.objective_time();
  d.scenario_objectives.assign(m.scenario_objectives().begin(), m.scenario_objectives().end());
  return d;
}

optimiser::NlpStatus status(const std::string& text) {
  for (int k = 0; k <= static_cast<int>(optimiser::NlpStatus::kFailed); ++k)
    if (optimiser::toString(static_cast<optimiser::NlpStatus>(k)) == text) return static_cast<optimiser::NlpStatus>(k);
  throw ValidationError("result.status", "'" + text + "'", "a status this program knows (a newer server?)");
}

template <class Map>
std::map<std::string, typename Map::mapped_type> ordered(const Map& m) {
  return {m.begin(), m.end()};
}

}  // namespace

void toMessage(const optimiser::DesignResult& d, v1::OptimisationResult* o) {
  o->set_status(std::string(optimiser::toString(d.status)));
  o->set_message(d.message);
  toMessage(d.optimum, o->mutable_optimum());
  toMessage(d.reference, o->mutable_reference());
  o->set_iterations(d.iterations);
  o->set_evaluations(d.evaluations);
  for (const auto& c : d.constraints) {
    v1::ConstraintReport* m = o->add_constraints();
    m->set_name(c.name);
    m->set_output(c.output);
    m->set_scenario(c.scenario);
    if (std::isfinite(c.lower)) m->set_lower(c.lower);
    if (std::isfinite(c.upper)) m->set_upper(c.upper);
    m->set_value(c.value);
    m->set_reference_value(c.reference_value);
    m->set_slack(c.slack);
    m->set_reference_slack(c.reference_slack);
    m->set_active(c.active);
    m->set_active_bound(c.active_bound);
    m->set_sensitivity(c.sensitivity);
  }
  for (const auto& v : d.variable_reports) {
    v1::VariableReport* m = o->add_variable_reports();
    m->set_name(v.name);
    m->set_value(v.value);
    m->set_lower(v.lower);
    m->set_upper(v.upper);
    m->set_active_bound(v.active_bound);
    m->set_bound_sensitivity(v.bound_sensitivity);
    m->set_gradient(v.gradient);
    m->set_feasible_lower(v.feasible_lower);
    m->set_feasible_upper(v.feasible_upper);
    m->set_limited_below_by(v.limited_below_by);
    m->set_limited_above_by(v.limited_above_by);
    m->set_objective_variation(v.objective_variation);
    m->set_feasible_variation(v.feasible_variation);
    m->set_flat(v.flat);
  }
  for (const auto& s : d.outputs) {
    v1::ScenarioOutputs* m = o->add_outputs();
    m->set_scenario(s.scenario);
    for (const auto& [k, v] : s.optimum) (*m->mutable_optimum())[k] = v;
    for (const auto& [k, v] : s.reference) (*m->mutable_reference())[k] = v;
    for (const auto& [k, v] : s.optimum_errors) (*m->mutable_optimum_errors())[k] = v;
    for (const auto& [k, v] : s.reference_errors) (*m->mutable_reference_errors())[k] = v;
  }
  o->set_kkt_residual(d.kkt_residual);
}

optimiser::DesignResult fromMessage(const v1::OptimisationResult& r, std::vector<optimiser::NlpProgress> history) {
  optimiser::DesignResult d;
  d.status = status(r.status());
  d.message = r.message();
  d.optimum = fromMessage(r.optimum());
  d.reference = fromMessage(r.reference());
  d.iterations = r.iterations();
  d.evaluations = r.evaluations();
  d.history = std::move(history);
  for (const auto& m : r.constraints()) {
    optimiser::ConstraintReport c;
    c.name = m.name();
    c.output = m.output();
    c.scenario = m.scenario();
    if (m.has_lower()) c.lower = m.lower();
    if (m.has_upper()) c.upper = m.upper();
    c.value = m.value();
    c.reference_value = m.reference_value();
    c.slack = m.slack();
    c.reference_slack = m.reference_slack();
    c.active = m.active();
    c.active_bound = m.active_bound();
    c.sensitivity = m.sensitivity();
    d.constraints.push_back(c);
  }
  for (const auto& m : r.variable_reports()) {
    optimiser::VariableReport v;
    v.name = m.name();
    v.value = m.value();
    v.lower = m.lower();
    v.upper = m.upper();
    v.active_bound = m.active_bound();
    v.bound_sensitivity = m.bound_sensitivity();
    v.gradient = m.gradient();
    v.feasible_lower = m.feasible_lower();
    v.feasible_upper = m.feasible_upper();
    v.limited_below_by = m.limited_below_by();
    v.limited_above_by = m.limited_above_by();
    v.objective_variation = m.objective_variation();
    v.feasible_variation = m.feasible_variation();
    v.flat = m.flat();
    d.variable_reports.push_back(v);
  }
  for (const auto& m : r.outputs()) {
    optimiser::ScenarioOutputs s;
    s.scenario = m.scenario();
    s.optimum = ordered(m.optimum());
    s.reference = ordered(m.reference());
    s.optimum_errors = ordered(m.optimum_errors());
    s.reference_errors = ordered(m.reference_errors());
    d.outputs.push_back(s);
  }
  d.kkt_residual = r.kkt_residual();
  return d;
}

void toMessage(const optimiser::ParetoResult& r, v1::ParetoFront* out) {
  for (const auto& p : r.points) {
    v1::ParetoPoint* m = out->add_points();
    if (std::isfinite(p.bound)) m->set_bound(p.bound);
    m->set_status(std::string(optimiser::toString(p.status)));
    m->set_message(p.message);
    for (const auto& [k, v] : p.variables) (*m->mutable_variables())[k] = v;
    m->set_objective(p.objective);
    m->set_versus(p.versus);
    m->set_dominated(p.dominated);
  }
  out->set_objective(r.objective);
  out->set_versus(r.versus);
  out->set_versus_scenario(r.versus_scenario);
  out->set_evaluations(r.evaluations);
  out->set_monotone(r.monotone);
}

optimiser::ParetoResult fromMessage(const v1::ParetoFront& m) {
  optimiser::ParetoResult r;
  for (const auto& q : m.points()) {
    optimiser::ParetoPoint p;
    p.bound = q.has_bound() ? q.bound() : INFINITY;
    p.status = status(q.status());
    p.message = q.message();
    p.variables = ordered(q.variables());
    p.objective = q.objective();
    p.versus = q.versus();
    p.dominated = q.dominated();
    r.points.push_back(p);
  }
  r.objective = m.objective();
  r.versus = m.versus();
  r.versus_scenario = m.versus_scenario();
  r.evaluations = m.evaluations();
  r.monotone = m.monotone();
  return r;
}

optimiser::StudyResult fromMessage(const v1::StudyResult& m) {
  optimiser::StudyResult out;
  out.failed = m.failed();
  for (const auto& row : m.rows()) {
    optimiser::StudyRow s;
    s.inputs.assign(row.inputs().begin(), row.inputs().end());
    s.outcome.ok = row.result().ok();
    s.outcome.error = row.result().error();
    for (const auto& [k, v] : row.result().values()) s.outcome.values[k] = v;
    out.rows.push_back(std::move(s));
  }
  return out;
}

}  // namespace wheelset::proto
