#pragma once
// Internal: a design problem as the NLP sees it. Points (natural units) x scenarios become one
// batch of cases over the cores, each scenario evaluating only the outputs it needs (its
// objective if it takes part, the bounds set at it), and the values come back in the NLP's
// order: one objective per objective scenario, one constraint per expanded bound.

#include <vector>

#include "wheelset/optimiser/design_optimisation.hpp"

namespace wheelset::optimiser::detail {

class DesignModel {
 public:
  DesignModel(const DesignProblem& p, int threads);

  /// The NLP's batch function (nlp.hpp): never throws for a bad point. Constraint values come
  /// divided by constraintScale(i), so that the NLP's one absolute tolerance is relative to each
  /// bound (1e-6 m would be 0.03 % of a 3 mm deflection limit, 1e-6 1/s nothing of a margin).
  std::vector<PointValues> evaluate(const std::vector<std::vector<double>>& points);
  /// The objective as the NLP aggregates it (weighted mean or worst case over objective scenarios).
  double aggregate(const std::vector<double>& objectives) const;
  /// The scenario's case at design point x.
  AnalysisCase caseAt(std::size_t scenario, const std::vector<double>& x) const;

  const DesignProblem& problem() const { return p_; }
  const std::vector<DesignProblem::BoundAt>& constraints() const { return constraints_; }
  int threads() const { return threads_; }
  /// The magnitude of constraint i's finite bound(s) (1 for a zero bound).
  double constraintScale(std::size_t i) const { return scale_[i]; }
  /// The constraint values in their own units from a point's (scaled) values.
  std::vector<double> unscaled(const std::vector<double>& constraints) const;
  /// Case evaluations so far, by this model and by whoever reports theirs with count().
  int caseEvaluations() const { return case_evaluations_; }
  void count(std::size_t cases) { case_evaluations_ += static_cast<int>(cases); }

 private:
  const DesignProblem& p_;
  int threads_;
  std::vector<std::size_t> objective_scenarios_;
  std::vector<DesignProblem::BoundAt> constraints_;
  std::vector<std::vector<CaseOutput>> outputs_;  // per scenario; empty: not evaluated
  std::vector<std::size_t> slot_;                 // a scenario's index among one point's cases
  std::size_t per_point_ = 0;                     // cases per point
  std::vector<double> scale_;                     // per expanded constraint
  int case_evaluations_ = 0;
};

}  // namespace wheelset::optimiser::detail
