#pragma once
// Internal to the Ipopt layer: the model seen in variables scaled to [0, 1], with its cache and
// finite-difference derivatives, and the multi-start sampling. Not installed, not public.

#include "wheelset/optimiser/latin_hypercube.hpp"
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/optimiser/nlp.hpp"

namespace wheelset::optimiser::detail {

/// The model at one point, checked: ok = false if the caller said so or a value is not finite.
struct Sample {
  bool ok = false;
  std::string error;
  std::vector<double> objectives;   ///< per scenario
  std::vector<double> constraints;  ///< per Constraint
  double objective = 0.0;           ///< aggregated (weighted mean or max)
  double infeasibility = 0.0;       ///< max constraint violation, constraint units
};

/// d/du of every objective and constraint at one point, u the scaled variables.
struct Derivatives {
  bool ok = false;
  std::string error;
  std::vector<std::vector<double>> objectives;   ///< [scenario][variable]
  std::vector<std::vector<double>> constraints;  ///< [constraint][variable]
  std::vector<double> aggregate;                 ///< weighted-mean objective (kWeightedMean only)
};

/// The problem in scaled variables u = (x - lower) / (upper - lower), with a cache of recent
/// points so repeated requests at one u cost nothing. Counts every point evaluated.
class ScaledModel {
 public:
  ScaledModel(const NlpProblem& problem, double fd_step);

  std::size_t variables() const { return problem_.variables.size(); }
  std::vector<double> toNatural(const std::vector<double>& u) const;  // clamped into the bounds
  std::vector<double> toScaled(const std::vector<double>& x) const;

  const Sample& at(const std::vector<double>& u);
  const Derivatives& derivativesAt(const std::vector<double>& u);
  /// u of the latest derivatives: Ipopt asks for them only at accepted iterates.
  const std::vector<double>& latestDerivativePoint() const { return derivative_u_; }

  int evaluations() const { return evaluations_; }

 private:
  std::vector<Sample> evaluateBatch(const std::vector<std::vector<double>>& u_points);
  Sample check(PointValues values) const;
  const Sample* cached(const std::vector<double>& u) const;
  const Sample& remember(const std::vector<double>& u, Sample sample);

  const NlpProblem& problem_;
  double fd_step_;
  std::vector<double> weights_;  // normalised, kWeightedMean
  std::deque<std::pair<std::vector<double>, Sample>> recent_;
  std::vector<double> derivative_u_;
  Derivatives derivatives_;
  int evaluations_ = 0;
};

/// What one start needs besides the model, and what its solve reports back.
struct StartContext {
  int start = 0;
  const NlpOptions* options = nullptr;
  std::chrono::steady_clock::time_point began;  ///< when minimise() began (evaluation rate)
  std::vector<NlpProgress>* history = nullptr;  ///< every start appends its progress here
  bool cancelled = false;
  std::string last_failure;     ///< the model's latest failure reason
  std::vector<double> final_u;  ///< Ipopt's final point, scaled
};

/// One Ipopt solve from x0 (natural units), serialised process-wide (ipopt_minimise.cpp).
NlpStartResult solveStart(const NlpProblem& problem, const NlpOptions& options, ScaledModel& model,
                          const std::vector<double>& x0, StartContext& ctx);

/// Copies the values at the final point into the start's result.
void fill(NlpStartResult& result, const Sample& sample, const NlpOptions& options);

/// Interior points never touch a bound: u with variables within 1e-6 of a bound put onto it,
/// if the model agrees there (evaluates, stays feasible, no worse than the tolerance); else u.
std::vector<double> snapToBounds(const std::vector<double>& u, ScaledModel& model, const NlpOptions& options);

using wheelset::optimiser::latinHypercube;  // public: wheelset/optimiser/latin_hypercube.hpp

}  // namespace wheelset::optimiser::detail
