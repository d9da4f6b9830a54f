#pragma once
// Internal pieces of fitLeastSquares, free of Ceres: the parameter spaces, the batch evaluator
// with its finite-difference Jacobian, and the SVD-based uncertainty analysis.

#include <Eigen/Core>

#include <exception>
#include <string>
#include <vector>

#include "wheelset/optimiser/least_squares.hpp"

namespace wheelset::optimiser::detail {

/// Internal space: ln(value) for log_scale parameters, the value otherwise.
class ParameterSpace {
 public:
  explicit ParameterSpace(const std::vector<FitParameter>& parameters);
  std::size_t size() const { return params_.size(); }
  double lower(std::size_t i) const { return lower_[i]; }  ///< internal; may be -inf
  double upper(std::size_t i) const { return upper_[i]; }  ///< internal; may be +inf
  double toInternal(std::size_t i, double natural) const;
  /// Clamped to [lower, upper] in natural units: exp(ln(upper)) may round above upper.
  double toNatural(std::size_t i, double internal) const;
  std::vector<double> toNatural(const double* internal) const;
  /// Unit of parameter i's internal coordinate at `natural`: 1 (one e-fold) for log_scale,
  /// FitParameter::scale or its automatic value otherwise.
  double unit(std::size_t i, double natural) const;
  /// d natural / d internal: the value for log_scale (delta method), 1 otherwise.
  double naturalPerInternal(std::size_t i, double natural) const;
  const FitParameter& parameter(std::size_t i) const { return params_[i]; }

 private:
  std::vector<FitParameter> params_;
  std::vector<double> lower_, upper_;
};

/// Evaluates the caller's batch at internal points, caching the last centre (and its Jacobian)
/// so that Ceres' calls for the same point, one per residual block, cost one batch.
class BatchEvaluator {
 public:
  BatchEvaluator(const LeastSquaresProblem& problem, const ParameterSpace& space, double fd_relative_step);

  /// Residuals at internal x, and the m x n internal-space Jacobian when `jacobian`. False on a
  /// failed evaluation (reason in lastFailure()) or after a contract error (fatal()).
  bool evaluate(const double* x, bool jacobian);
  const std::vector<double>& residuals() const { return residuals_; }
  const Eigen::MatrixXd& jacobian() const { return jacobian_; }

  int evaluations() const { return evaluations_; }
  int batches() const { return batches_; }
  const std::string& lastFailure() const { return last_failure_; }
  /// A contract error or exception from the caller's batch; the fit stops and rethrows it.
  std::exception_ptr fatal() const { return fatal_; }
  void setFatal(std::exception_ptr e) { if (!fatal_) fatal_ = e; }
  /// The caller's cancellation stopped an evaluation (numerics/cancellation.hpp): every later
  /// evaluation fails at once and the fit ends cancelled at its next callback.
  bool cancelled() const { return cancelled_; }

 private:
  /// Evaluates internal points; false if any fails (the first failure is recorded).
  bool runBatch(const std::vector<std::vector<double>>& points, std::vector<std::vector<double>>& out);
  bool computeJacobian(bool with_centre);
  std::string describe(const std::vector<double>& natural) const;

  const LeastSquaresProblem& problem_;
  const ParameterSpace& space_;
  double fd_step_;
  std::vector<double> x_;  // cached centre (internal)
  bool have_centre_ = false, centre_ok_ = false, have_jacobian_ = false, jacobian_ok_ = false;
  std::vector<double> residuals_;
  Eigen::MatrixXd jacobian_;
  int evaluations_ = 0, batches_ = 0;
  std::string last_failure_;
  std::exception_ptr fatal_;
  bool cancelled_ = false;
};

/// Identifiability and covariance from the internal Jacobian at the solution.
struct Uncertainty {
  std::vector<double> singular_values;  ///< n, descending, of J·D
  std::size_t rank = 0;
  std::vector<bool> identifiable;
  Eigen::MatrixXd unscaled;  ///< pseudo-inverse of JᵀJ, internal space
};
/// column_unit: D, the unit of each internal coordinate (ParameterSpace::unit).
Uncertainty analyseJacobian(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& column_unit,
                            double threshold, double null_space_tolerance);

}  // namespace wheelset::optimiser::detail
