#include "remote_design.hpp"

#include <cmath>

#include "design_message.hpp"
#include "report_message.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

v1::StartOptimisationRequest toRequest(const optimiser::DesignProblem& p, const optimiser::DesignOptions& o) {
  v1::StartOptimisationRequest r;
  for (const auto& v : p.variables) {
    v1::DesignVariable* m = r.add_variables();
    m->set_name(v.name);
    m->set_lower(v.lower);
    m->set_upper(v.upper);
    if (v.start) m->set_start(*v.start);
  }
  for (const auto& s : p.scenarios) {
    v1::Scenario* m = r.add_scenarios();
    m->set_name(s.name);
    *m->mutable_case_() = proto::toMessage(s.analysis_case);
    m->set_weight(s.weight);
    m->set_in_objective(s.in_objective);
  }
  r.set_objective(info(p.objective).name);
  r.set_aggregation(p.aggregation == optimiser::Aggregation::kWeightedMean ? v1::AGGREGATION_WEIGHTED_MEAN
                                                                           : v1::AGGREGATION_WORST_CASE);
  for (const auto& c : p.constraints) {
    v1::OutputBound* m = r.add_constraints();
    m->set_output(info(c.output).name);
    if (std::isfinite(c.lower)) m->set_lower(c.lower);
    if (std::isfinite(c.upper)) m->set_upper(c.upper);
    m->set_scenario(c.scenario);
  }
  r.set_max_iterations(o.nlp.max_iterations);
  r.set_tolerance(o.relative_tolerance);
  r.set_starts(o.nlp.starts);
  r.set_seed(o.nlp.seed);
  r.set_time_recheck(o.time_recheck);
  return r;
}

optimiser::NlpProgress toProgress(const v1::JobEvent& e, const optimiser::DesignProblem& p) {
  optimiser::NlpProgress g;
  g.start = e.start();
  g.iteration = e.iteration();
  g.evaluations = static_cast<int>(e.evaluations_done());
  g.objective = e.objective();
  g.infeasibility = e.infeasibility();
  for (const auto& v : p.variables) {
    const auto it = e.current_point().find(v.name);
    g.x.push_back(it == e.current_point().end() ? std::nan("") : it->second);
  }
  return g;
}

optimiser::DesignResult fromResult(const v1::OptimisationResult& r, std::vector<optimiser::NlpProgress> history) {
  return proto::fromMessage(r, std::move(history));
}

v1::StartStudyRequest toRequest(const optimiser::StudySpec& s) {
  v1::StartStudyRequest r;
  *r.mutable_base_case() = proto::toMessage(s.base);
  for (const auto& v : s.variables) {
    v1::StudyVariable* m = r.add_variables();
    m->set_name(v.name);
    m->set_lower(v.lower);
    m->set_upper(v.upper);
    m->set_levels(v.levels);
  }
  for (CaseOutput o : s.outputs) r.add_outputs(info(o).name);
  r.set_design(s.design == optimiser::StudyDesign::kGrid ? v1::STUDY_DESIGN_GRID : v1::STUDY_DESIGN_LATIN_HYPERCUBE);
  r.set_samples(s.samples);
  r.set_seed(s.seed);
  return r;
}

optimiser::StudyResult fromResult(const v1::StudyResult& r) { return proto::fromMessage(r); }

}  // namespace wheelset::cli
