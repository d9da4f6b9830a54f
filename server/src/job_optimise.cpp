#include "job_runner.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "design_message.hpp"
#include "translate.hpp"

namespace wheelset::server {

// Ipopt's side of the job bodies, in its own unit so that the worker of studies, analyses and
// fits (wheelset-job-worker, which links Ceres) does not link Ipopt (CMakeLists.txt).
namespace {

// A Pareto front as an optimisation job: progress per point, the front in the result.
v1::JobResult runPareto(const v1::StartOptimisationRequest& r, const JobContext& ctx) {
  const optimiser::ParetoSpec spec = toParetoSpec(r);
  optimiser::DesignOptions options = toDesignOptions(r);
  options.threads = ctx.threads;
  // A cancel reaches the solves through the job's token (cancellation.hpp): Ipopt stops there.
  const optimiser::ParetoResult front = optimiser::paretoFront(spec, options, [&](const optimiser::ParetoPoint& p, int done, int total) {
    v1::JobEvent e;
    e.set_evaluations_done(done);
    e.set_evaluations_total(total);
    e.set_objective(p.objective);
    e.set_message("point " + std::to_string(done) + " / " + std::to_string(total) + ": " + info(spec.versus).name + " " +
                  formatValue(p.versus) + ", " + info(spec.problem.objective).name + " " + formatValue(p.objective));
    for (const auto& [k, v] : p.variables) (*e.mutable_current_point())[k] = v;
    ctx.progress(e);
  });
  v1::JobResult result;
  auto* o = result.mutable_optimisation();
  o->set_status(std::string(optimiser::toString(front.monotone ? optimiser::NlpStatus::kSolved : optimiser::NlpStatus::kFailed)));
  o->set_message(front.monotone ? "Pareto front, monotone" : "Pareto front, not monotone (a solve ended in a local optimum)");
  o->set_evaluations(front.evaluations);
  proto::toMessage(front, o->mutable_pareto());
  return result;
}

}  // namespace

v1::JobResult runOptimisation(const v1::StartOptimisationRequest& r, const JobContext& ctx) {
  if (r.has_pareto()) return runPareto(r, ctx);
  const optimiser::DesignProblem problem = toDesignProblem(r);
  optimiser::DesignOptions options = toDesignOptions(r);
  options.threads = ctx.threads;
  double best = std::numeric_limits<double>::infinity();
  std::map<std::string, double> best_point;
  options.nlp.progress = [&](const optimiser::NlpProgress& p) {
    v1::JobEvent e;
    e.set_iteration(p.iteration);
    e.set_start(p.start);
    e.set_objective(p.objective);
    e.set_infeasibility(p.infeasibility);
    e.set_evaluations_done(p.evaluations);
    std::map<std::string, double> point;
    for (std::size_t i = 0; i < p.x.size() && i < problem.variables.size(); ++i) point[problem.variables[i].name] = p.x[i];
    for (const auto& [k, v] : point) (*e.mutable_current_point())[k] = v;
    if (p.infeasibility <= options.nlp.constraint_tolerance && p.objective < best) {
      best = p.objective;
      best_point = point;
    }
    for (const auto& [k, v] : best_point) (*e.mutable_best_point())[k] = v;
    e.set_best_objective(best_point.empty() ? std::nan("") : best);
    ctx.progress(e);
    return !ctx.cancelled();
  };
  const optimiser::DesignResult d = optimiser::optimiseDesign(problem, options);
  v1::JobResult result;
  proto::toMessage(d, result.mutable_optimisation());
  return result;
}

}  // namespace wheelset::server
