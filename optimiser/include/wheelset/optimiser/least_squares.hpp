#pragma once
// Generic bounded nonlinear least-squares parameter identification (Ceres behind the project's own
// types). No physics here: the caller supplies a batch residual function, this layer fits, counts
// evaluations, and reports which parameters the data determine and how well.
//
// Spaces. Each parameter is fitted in an internal space: ln(value) when log_scale, the value
// itself otherwise. Bounds, the finite-difference step and the parameter tolerance act in that
// space; every point handed to the caller is in natural units and inside [lower, upper].
//
// Jacobian. Central differences; the centre and the 2n perturbed points of one Jacobian go to
// the caller in ONE batch call, so the caller may spread them over the cores. Near a bound the
// difference becomes one-sided and second order, (-3 f0 + 4 f(h) - f(2h)) / 2h, towards the
// feasible side: no point is ever evaluated outside the bounds. Cost: 2n+1 points per Jacobian
// (2n when the centre is cached). With any finite bound Ceres 2.1 runs a projected line search
// that asks for the gradient at each trial point, so a trial step also costs 2n+1 points.
//
// Uncertainty. From the (loss-corrected) Jacobian J at the solution, by an SVD of J·D that we do
// ourselves (Eigen JacobiSVD, internal space; not ceres::Covariance). D scales each column to a
// unit-free size (see FitParameter::scale) so that the identifiability test does not depend on
// the parameters' units. Directions with singular value < identifiability_threshold · largest are
// null directions; a parameter with a component above null_space_tolerance along them is not
// identifiable (std NaN), and the covariance of the rest is the pseudo-inverse
//   C = residual_variance · D (V_r S_r⁻² V_rᵀ) D,  residual_variance = 2 cost / (m − n),
// i.e. Ceres' unscaled (JᵀJ)⁻¹ scaled by the residual variance. With m <= n that variance is
// not defined: std and covariance are NaN (the correlation, which does not depend on it, is
// still given). Log-space variances are converted by the delta method: std = value · std_ln.
// The linearisation ignores the bounds: a parameter at a bound keeps its unconstrained std.

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset::optimiser {

/// One fitted parameter, natural units throughout.
///  - log_scale: fitted as ln(value); needs 0 < lower (finite); upper may be +inf.
///  - otherwise lower may be -inf and upper +inf.
///  - always lower < upper (a fixed value is not a fit parameter) and lower <= start <= upper.
struct FitParameter {
  std::string name;
  double start = 0, lower = 0, upper = 0;
  bool log_scale = false;
  /// Typical magnitude (natural units) of a linear parameter: the unit of its finite-difference
  /// step floor and of its Jacobian column in the identifiability SVD. 0: automatic,
  /// max(|start|, |value|), or the finite range upper - lower when both are 0, or 1. Unused for
  /// log_scale parameters, whose internal unit (one e-fold) is already unit-free.
  double scale = 0;
};

/// The caller's answer for one point: ok with residual_count finite residuals, or !ok with why.
struct ResidualValues {
  bool ok = false;
  std::string error;
  std::vector<double> residuals;
};

/// Residuals are already weighted by the caller, e.g. (log|model| - log|meas|) / sigma. Must
/// return one ResidualValues per point, in order; may evaluate the points in parallel. Called
/// from one thread at a time. An ok result with the wrong number of residuals, or a result list
/// of the wrong length, is a contract error (ValidationError from fitLeastSquares); an exception
/// thrown by the batch is rethrown from fitLeastSquares. A non-finite residual counts as a
/// failed evaluation of that point.
using ResidualBatch =
    std::function<std::vector<ResidualValues>(const std::vector<std::vector<double>>& points /* natural units */)>;

enum class RobustLoss { kNone, kHuber, kCauchy };

struct LeastSquaresProblem {
  std::vector<FitParameter> parameters;
  std::size_t residual_count = 0;
  std::vector<std::string> residual_names;  ///< optional; if given, one per residual
  ResidualBatch evaluate;
  /// Throws ValidationError naming the field, its value and the violated rule.
  void validate() const;
};

/// Reported at the end of every Ceres iteration (iteration 0 = the start point).
struct FitProgress {
  int iteration = 0;
  int evaluations = 0;  ///< points evaluated so far
  double cost = 0;      ///< of the current point (the last accepted one)
  std::vector<double> values;  ///< current point, natural units
};

struct LeastSquaresOptions {
  RobustLoss loss = RobustLoss::kNone;
  /// Residual size (in the caller's weighted units) where the robust loss starts to bend.
  double loss_scale = 1;
  int max_iterations = 100;
  double function_tolerance = 1e-10;   ///< Ceres: |Δcost| / cost
  double parameter_tolerance = 1e-10;  ///< Ceres: |Δx| / (|x| + tol), internal space
  /// Relative FD step. Central differences balance truncation (∝ h²) against round-off (∝ ε/h):
  /// the optimum is h ≈ ε^(1/3) ≈ 6e-6 for a model accurate to round-off. A model with
  /// solver noise δ wants h ≈ δ^(1/3): raise it (e.g. 1e-3 for δ ~ 1e-9).
  double fd_relative_step = 6e-6;
  /// Relative singular value (of the column-scaled Jacobian) below which a direction counts as
  /// unidentifiable. FD noise puts an exact null direction near 1e-10 relative (≈ h² and ε/h);
  /// 1e-6 stays well above that, and a direction below it would have a std 1e6 times that of
  /// the best-determined one (in scaled units): for engineering purposes not determined.
  double identifiability_threshold = 1e-6;
  /// A parameter whose unit vector has a component above this along the null directions is
  /// reported not identifiable. Numerical components of determined parameters are ~1e-9; any
  /// real component makes the std unbounded, so the tolerance only has to clear the noise.
  double null_space_tolerance = 1e-3;
  /// Called at the end of every iteration; return false to cancel (status kCancelled).
  std::function<bool(const FitProgress&)> progress;
  /// Throws ValidationError naming the field, its value and the violated rule.
  void validate() const;
};

enum class FitStatus { kConverged, kMaxIterations, kCancelled, kEvaluationFailed, kFailed };
std::string_view toString(FitStatus status);

struct FittedParameter {
  std::string name;
  /// For an unidentifiable parameter, wherever the fit left it along the null direction
  /// (usually near the start): not an estimate.
  double value = 0;
  double std_dev = 0;  ///< natural units; NaN if not identifiable or m <= n
  bool identifiable = false;
  bool at_bound = false;  ///< at (within round-off of) lower or upper
};

struct LeastSquaresResult {
  FitStatus status = FitStatus::kFailed;
  std::string message;
  std::vector<FittedParameter> parameters;
  Eigen::MatrixXd covariance;   ///< natural units, n x n; NaN rows/cols for unidentifiable
  Eigen::MatrixXd correlation;  ///< n x n; NaN rows/cols for unidentifiable
  double initial_cost = 0;      ///< Ceres convention: 1/2 sum rho(r_i^2); NaN if the start failed
  double cost = 0;              ///< at the returned point, same convention
  std::vector<double> residuals;     ///< caller's residuals at the returned point (no loss applied)
  std::vector<double> cost_history;  ///< cost of the current point after each iteration
  int iterations = 0;
  int evaluations = 0;         ///< points evaluated (centres and FD points)
  int evaluation_batches = 0;  ///< calls of the batch function
  /// n values, descending, of the column-scaled Jacobian J·D (zeros when m < n).
  std::vector<double> singular_values;
  std::size_t rank = 0;
  double residual_variance = 0;  ///< 2 cost / (m - n); NaN when m <= n
};

/// Fits problem.parameters to minimise 1/2 sum rho(r_i^2). Validates problem and options first
/// (ValidationError). A failed evaluation at the start returns kEvaluationFailed with the
/// caller's reason; later failed points shrink the trust region instead.
LeastSquaresResult fitLeastSquares(const LeastSquaresProblem& problem, const LeastSquaresOptions& options);

}  // namespace wheelset::optimiser
