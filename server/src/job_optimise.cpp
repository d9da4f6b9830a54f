#include "job_runner.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "design_message.hpp"
#include "translate.hpp"

namespace wheelset::server {

// Ipopt's side of the job bodies, in its own unit so that the worker of studies, analyses and
// fits (wheelset-job-worker, which links Ceres) does not link Ipopt (CMakeLists.txt).
v1::JobResult runOptimisation(const v1::StartOptimisationRequest& r, const JobContext& ctx) {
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
