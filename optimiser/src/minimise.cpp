// minimise(): the starts one after another, each snapped onto bounds it reached, the best reported.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "nlp_detail.hpp"

namespace wheelset::optimiser {
namespace {

// A final variable this close to a bound (fraction of its range) is snapped onto it.
constexpr double kSnapFraction = 1e-6;

// Feasible and lowest objective first, then least infeasible; evaluated before not.
bool better(const NlpStartResult& a, const NlpStartResult& b) {
  if (a.evaluated != b.evaluated) return a.evaluated;
  if (!a.evaluated) return false;
  if (a.feasible != b.feasible) return a.feasible;
  return a.feasible ? a.objective < b.objective : a.infeasibility < b.infeasibility;
}

std::vector<std::vector<double>> startPoints(const NlpProblem& p, const NlpOptions& options,
                                             const detail::ScaledModel& model) {
  std::vector<std::vector<double>> starts;
  std::vector<double> given;
  for (const Variable& v : p.variables) given.push_back(v.start);
  starts.push_back(given);
  const auto samples =
      detail::latinHypercube(static_cast<std::size_t>(options.starts - 1), p.variables.size(), options.seed);
  for (const auto& u : samples) starts.push_back(model.toNatural(u));
  return starts;
}

}  // namespace

namespace detail {

void fill(NlpStartResult& r, const Sample& s, const NlpOptions& options) {
  r.evaluated = s.ok;
  if (!s.ok) return;
  r.objective = s.objective;
  r.objectives = s.objectives;
  r.constraints = s.constraints;
  r.infeasibility = s.infeasibility;
  r.feasible = s.infeasibility <= options.constraint_tolerance;
}

// Interior points never reach a bound: snap variables within kSnapFraction onto it if the model
// agrees (evaluates, stays feasible, not worse than the tolerance).
std::vector<double> snapToBounds(const std::vector<double>& u, ScaledModel& model, const NlpOptions& options) {
  std::vector<double> snapped = u;
  for (double& v : snapped) {
    if (v <= kSnapFraction) v = 0.0;
    else if (v >= 1.0 - kSnapFraction) v = 1.0;
  }
  if (snapped == u) return u;
  const Sample before = model.at(u);
  const Sample& after = model.at(snapped);
  if (!after.ok) return u;
  if (!before.ok) return snapped;
  const bool feasible = after.infeasibility <= std::max(options.constraint_tolerance, before.infeasibility);
  const bool no_worse =
      after.objective <= before.objective + options.tolerance * std::max(1.0, std::abs(before.objective));
  return feasible && no_worse ? snapped : u;
}

}  // namespace detail

NlpResult minimise(const NlpProblem& problem, const NlpOptions& options) {
  problem.validate();
  options.validate();
  NlpResult result;
  detail::ScaledModel model(problem, options.fd_relative_step);
  const auto began = std::chrono::steady_clock::now();
  bool cancelled = false;
  for (const std::vector<double>& x0 : startPoints(problem, options, model)) {
    detail::StartContext ctx;
    ctx.start = static_cast<int>(result.per_start.size());
    ctx.options = &options;
    ctx.began = began;
    ctx.history = &result.history;
    result.per_start.push_back(detail::solveStart(problem, options, model, x0, ctx));
    result.iterations += result.per_start.back().iterations;
    if (ctx.cancelled) {
      cancelled = true;
      break;
    }
  }
  result.evaluations = model.evaluations();

  std::size_t best = 0;
  for (std::size_t k = 1; k < result.per_start.size(); ++k)
    if (better(result.per_start[k], result.per_start[best])) best = k;
  const NlpStartResult& b = result.per_start[best];
  result.best_start = static_cast<int>(best);
  result.status = cancelled ? NlpStatus::kCancelled : b.status;
  result.message = cancelled ? "cancelled by the progress callback; best start: " + b.message : b.message;
  result.x = b.x;
  result.evaluated = b.evaluated;
  result.objective = b.objective;
  result.objectives = b.objectives;
  result.constraints = b.constraints;
  result.infeasibility = b.infeasibility;
  result.feasible = b.feasible;
  return result;
}

}  // namespace wheelset::optimiser
