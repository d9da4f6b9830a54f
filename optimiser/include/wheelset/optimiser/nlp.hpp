#pragma once
// Generic bound- and constraint-limited design optimisation (Ipopt 3.11 behind the project's own
// types; no physics here). The caller supplies a batch function that evaluates the model at many
// points at once, so one gradient (2n perturbed points) can be spread over the cores.
//
//   min  aggregate_k f_k(x)   s.t.  c_lower <= c(x) <= c_upper,  lower <= x <= upper
//
// How the points are chosen:
//  - Internally every variable is scaled to [0, 1] by its bounds (a stiffness of 5e6..6e7 N/m
//    and a damping degree of 0.01..0.5 then look alike to the solver); x is reported in natural
//    units everywhere (results, progress, the batch function's points).
//  - Gradients and the dense constraint Jacobian are central finite differences in the scaled
//    variables, all 2n perturbed points in one batch call. Near a bound the difference is
//    one-sided second order (3 points) inward, so no point is ever outside the bounds. A point
//    the caller reports failed is left out of the difference (first-order from the other side).
//  - Values at a point already evaluated are cached: eval_f/eval_g/gradients at one x cost one
//    evaluation of the centre and one batch of 2n points at most.
//  - Ipopt runs with a limited-memory Hessian, no bound relaxation, honoured original bounds,
//    and is serialised process-wide (MUMPS is not thread-safe); the parallelism is the caller's,
//    inside each batch.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset::optimiser {

/// A design variable in its natural units. lower < upper, both finite; lower <= start <= upper.
struct Variable {
  std::string name;
  double lower = 0.0;
  double upper = 1.0;
  double start = 0.0;
};

/// A constraint lower <= c(x) <= upper on a value the caller computes (already aggregated over
/// scenarios by the caller). lower == upper is an equality; at least one bound is finite.
struct Constraint {
  std::string name;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/// The model at one point. ok = false marks a failed evaluation (the solver then shortens its
/// step); `error` says why. A non-finite value counts as a failure too.
struct PointValues {
  bool ok = false;
  std::string error;
  std::vector<double> objectives;   ///< one per scenario
  std::vector<double> constraints;  ///< one per Constraint
};

/// Evaluates the model at every point (natural units); returns one PointValues per point, in
/// order. Must not throw for a bad point (report ok = false): an exception, or a result of the
/// wrong shape, is a programming error and propagates out of minimise().
using BatchFunction = std::function<std::vector<PointValues>(const std::vector<std::vector<double>>& points)>;

/// How the scenario objectives f_k become one objective.
enum class Aggregation {
  kWeightedMean,  ///< sum_k w_k f_k / sum_k w_k
  kWorstCase,     ///< max_k f_k, as an epigraph: min t s.t. f_k(x) - t <= 0 (smooth for Ipopt)
};

struct NlpProblem {
  std::vector<Variable> variables;      ///< at least one; names unique and non-empty
  std::vector<Constraint> constraints;  ///< may be empty
  std::size_t scenarios = 1;            ///< >= 1; size of PointValues::objectives
  Aggregation aggregation = Aggregation::kWeightedMean;
  std::vector<double> weights;  ///< kWeightedMean only: empty = equal, else one per scenario, >= 0, sum > 0
  BatchFunction evaluate;       ///< required

  /// Throws ValidationError naming the field, its value and the violated rule.
  void validate() const;
};

/// One Ipopt iteration, in natural units.
struct NlpProgress {
  int start = 0;                      ///< index of the start (0: the given start point)
  int iteration = 0;                  ///< Ipopt's iteration counter within this start
  int evaluations = 0;                ///< points evaluated so far in this minimise() call, all starts
  double objective = 0;               ///< aggregated objective at the current iterate
  double infeasibility = 0;           ///< max constraint violation at the current iterate, constraint units
  std::vector<double> x;              ///< current iterate, natural units
  double evaluations_per_second = 0;  ///< evaluations / wall time since minimise() began
};

struct NlpOptions {
  int max_iterations = 100;  ///< Ipopt max_iter per start, >= 0
  /// Ipopt `tol`: the KKT error of the scaled problem (variables in [0, 1], objective and
  /// constraints in the caller's units, down-scaled by Ipopt when a gradient exceeds 100). Choose
  /// it relative to the objective's magnitude; finite differences limit it to roughly 1e-9 relative.
  double tolerance = 1e-7;
  /// Ipopt `constr_viol_tol`, absolute in the constraints' units; also the feasibility test used
  /// to choose among starts.
  double constraint_tolerance = 1e-6;
  /// Ipopt `compl_inf_tol`, slack x multiplier in objective units. Ipopt's 1e-4 leaves a weakly
  /// priced active constraint (a multiplier of 0.01 N per 1/s) 1e-2 inside its bound, so that
  /// no report can tell it is active; 1e-8 brings it to ~1e-6 at a few more iterations.
  double complementarity_tolerance = 1e-8;
  /// Finite-difference step as a fraction of each variable's range, in (0, 0.1]. 1e-5 is near
  /// the optimum eps^(1/3) = 6e-6 for a central difference of a smooth double-precision model,
  /// slightly larger so that a model with a little solver noise of its own (~1e-12 relative)
  /// still gives gradients good to ~1e-7.
  double fd_relative_step = 1e-5;
  /// Number of starts, >= 1: the first is the given start point, the others a Latin hypercube
  /// over the bounds seeded by `seed` (std::mt19937_64, own mapping: the same points on every
  /// platform). The starts are solved one after another.
  int starts = 1;
  std::uint64_t seed = 1;
  /// Called after every iteration of every start; return false to cancel (minimise then returns
  /// kCancelled with the best point so far). Runs on the thread that called minimise(), inside
  /// the process-wide Ipopt lock: it must not call minimise() itself.
  std::function<bool(const NlpProgress&)> progress;

  /// Throws ValidationError naming the field, its value and the violated rule.
  void validate() const;
};

enum class NlpStatus {
  kSolved,            ///< Ipopt converged to `tolerance`
  kAcceptable,        ///< Ipopt's acceptable level, or a feasible point where the step became too small
  kMaxIterations,     ///< max_iterations reached
  kCancelled,         ///< the progress callback returned false
  kInfeasible,        ///< Ipopt detected local infeasibility
  kEvaluationFailed,  ///< the model failed at the start point (or everywhere around an iterate)
  kFailed,            ///< any other Ipopt failure (message says which)
};
std::string_view toString(NlpStatus status);

/// The outcome of one start.
struct NlpStartResult {
  NlpStatus status = NlpStatus::kFailed;
  std::string message;        ///< Ipopt's return status (and the model's reason for a failure)
  std::vector<double> start;  ///< start point, natural units
  std::vector<double> x;      ///< final point, natural units
  bool evaluated = false;     ///< the model gave values at x (objective/objectives/constraints valid)
  double objective = std::numeric_limits<double>::quiet_NaN();      ///< aggregated, at x
  std::vector<double> objectives;                                   ///< per scenario, at x
  std::vector<double> constraints;                                  ///< per Constraint, at x
  double infeasibility = std::numeric_limits<double>::quiet_NaN();  ///< max violation at x
  bool feasible = false;  ///< evaluated and infeasibility <= constraint_tolerance
  int iterations = 0;
  int evaluations = 0;  ///< points evaluated for this start
};

struct NlpResult {
  NlpStatus status = NlpStatus::kFailed;  ///< the best start's status (kCancelled if cancelled)
  std::string message;
  std::vector<double> x;
  bool evaluated = false;
  double objective = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> objectives;
  std::vector<double> constraints;
  double infeasibility = std::numeric_limits<double>::quiet_NaN();
  bool feasible = false;
  int iterations = 0;                ///< all starts
  int evaluations = 0;               ///< every point the batch function received, all starts
  std::vector<NlpProgress> history;  ///< every progress report, all starts in order
  int best_start = 0;                ///< index into per_start of the result reported above
  std::vector<NlpStartResult> per_start;
};

/// Minimises the problem. Chooses the best start: a feasible one with the lowest objective (ties
/// to the earlier start); if none is feasible, the least infeasible evaluated one. A variable that
/// Ipopt leaves within 1e-6 of its range of a bound is snapped exactly onto the bound (interior
/// points never touch it) when the snapped point evaluates, stays feasible and no worse than
/// `tolerance` relative. Throws ValidationError for a bad problem or bad options. Thread-safe:
/// concurrent calls wait for each other's Ipopt solves (one at a time per process).
NlpResult minimise(const NlpProblem& problem, const NlpOptions& options);

}  // namespace wheelset::optimiser
