#include "wheelset/optimiser/design_optimisation.hpp"

#include <algorithm>
#include <cmath>

#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

std::vector<CaseOutput> neededOutputs(const DesignProblem& p, CaseOutput objective) {
  std::vector<CaseOutput> out = {objective};
  for (const auto& c : p.constraints)
    if (std::find(out.begin(), out.end(), c.output) == out.end()) out.push_back(c.output);
  return out;
}

AnalysisCase atDesign(const AnalysisCase& base, const DesignProblem& p, const std::vector<double>& x) {
  AnalysisCase c = base;
  for (std::size_t i = 0; i < x.size(); ++i) c.set(p.variables[i].name, x[i]);
  return c;
}

// Aggregated objective as the NLP reports it.
double aggregate(const DesignProblem& p, const std::vector<double>& f) {
  if (p.aggregation == Aggregation::kWorstCase) return *std::max_element(f.begin(), f.end());
  double sw = 0, s = 0;
  for (std::size_t k = 0; k < f.size(); ++k) sw += p.scenarios[k].weight, s += p.scenarios[k].weight * f[k];
  return s / sw;
}

}  // namespace

DesignResult optimiseDesign(const DesignProblem& p, const DesignOptions& o) {
  p.validate();
  const std::size_t ns = p.scenarios.size();
  const std::vector<CaseOutput> outputs = neededOutputs(p, p.objective);
  int case_evaluations = 0;
  // Points x scenarios -> one batch of cases over the cores.
  auto evaluate = [&](const std::vector<std::vector<double>>& points) {
    std::vector<AnalysisCase> cases;
    for (const auto& x : points)
      for (const auto& s : p.scenarios) cases.push_back(atDesign(s.analysis_case, p, x));
    const std::vector<CaseOutcome> r = evaluateBatch(cases, outputs, o.threads);
    case_evaluations += static_cast<int>(cases.size());
    std::vector<PointValues> out(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      PointValues& v = out[k];
      v.ok = true;
      for (std::size_t s = 0; s < ns; ++s) {
        const CaseOutcome& c = r[k * ns + s];
        if (!c.ok) {
          v.ok = false;
          v.error = p.scenarios[s].name + ": " + c.error;
          break;
        }
        v.objectives.push_back(c.values.at(info(p.objective).name));
        for (const auto& b : p.constraints) v.constraints.push_back(c.values.at(info(b.output).name));
      }
    }
    return out;
  };
  NlpProblem nlp;
  const AnalysisCase& first = p.scenarios.front().analysis_case;
  for (const auto& v : p.variables) {
    const double start = v.start ? *v.start : std::clamp(first.get(v.name), v.lower, v.upper);
    nlp.variables.push_back({v.name, v.lower, v.upper, start});
  }
  for (std::size_t s = 0; s < ns; ++s)
    for (const auto& b : p.constraints)
      nlp.constraints.push_back({std::string(info(b.output).name) + " @ " + p.scenarios[s].name, b.lower, b.upper});
  nlp.scenarios = ns;
  nlp.aggregation = p.aggregation;
  if (p.aggregation == Aggregation::kWeightedMean)
    for (const auto& s : p.scenarios) nlp.weights.push_back(s.weight);
  nlp.evaluate = evaluate;

  DesignResult out;
  std::vector<double> x_ref;
  for (const auto& v : nlp.variables) x_ref.push_back(v.start);
  // The optimum and the reference design, each with the linearised and the time-domain value.
  auto point = [&](const std::vector<double>& x) {
    DesignPoint d;
    for (std::size_t i = 0; i < x.size(); ++i) d.variables[p.variables[i].name] = x[i];
    const CaseOutput time_output = timeDomainCounterpart(p.objective);
    std::vector<AnalysisCase> cases;
    for (const auto& s : p.scenarios) cases.push_back(atDesign(s.analysis_case, p, x));
    std::vector<CaseOutput> wanted = {p.objective};
    if (o.time_recheck && time_output != p.objective) wanted.push_back(time_output);
    const auto res = evaluateBatch(cases, wanted, o.threads);
    case_evaluations += static_cast<int>(cases.size());
    std::vector<double> t;
    for (std::size_t s = 0; s < ns; ++s) {
      if (!res[s].ok) throw ValidationError("design.point", p.scenarios[s].name, "the design evaluates: " + res[s].error);
      d.scenario_objectives.push_back(res[s].values.at(info(p.objective).name));
      if (wanted.size() > 1) t.push_back(res[s].values.at(info(time_output).name));
    }
    d.objective = aggregate(p, d.scenario_objectives);
    if (!t.empty()) d.objective_time = aggregate(p, t);
    return d;
  };
  out.reference = point(x_ref);
  requireNonNegative("design.relative_tolerance", o.relative_tolerance);
  NlpOptions nlp_options = o.nlp;
  const double scale = std::abs(out.reference.objective);
  if (o.relative_tolerance > 0 && scale > 0) nlp_options.tolerance = o.relative_tolerance * scale;
  const NlpResult r = minimise(nlp, nlp_options);
  out.status = r.status;
  out.message = r.message;
  out.iterations = r.iterations;
  out.history = r.history;
  if (r.evaluated && r.status == NlpStatus::kCancelled) {
    // Stopped: the best point as the solver last evaluated it (linearised), no re-check (new
    // evaluations are what a cancel stops).
    for (std::size_t i = 0; i < r.x.size(); ++i) out.optimum.variables[p.variables[i].name] = r.x[i];
    out.optimum.objective = r.objective;
    out.optimum.scenario_objectives = r.objectives;
  } else if (r.evaluated) {
    out.optimum = point(r.x);
  }
  out.evaluations = case_evaluations;
  return out;
}

}  // namespace wheelset::optimiser
