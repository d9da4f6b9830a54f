// fitLeastSquares: the Ceres problem (one cost function class over one parameter block),
// cancellation through an IterationCallback, and the result with its uncertainty.
#include <ceres/ceres.h>
#include <glog/logging.h>  // InitGoogleLogging

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include "least_squares_internal.hpp"
#include "wheelset/optimiser/least_squares.hpp"

namespace wheelset::optimiser {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A coordinate this close to a bound (relative, internal space) is at it: Ceres projects steps
// onto the box exactly, and a fit with FD steps ~1e-5 cannot tell the difference anyway.
constexpr double kAtBoundTolerance = 1e-8;

// Residual rows [begin, begin + count) of the one parameter block; all blocks share the
// evaluator, whose cache turns the per-block calls for one point into one batch.
class BatchRowsCost final : public ceres::CostFunction {
 public:
  BatchRowsCost(detail::BatchEvaluator& evaluator, std::size_t begin, std::size_t count, std::size_t n)
      : evaluator_(evaluator), begin_(begin), n_(n) {
    set_num_residuals(static_cast<int>(count));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(n));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    if (!evaluator_.evaluate(parameters[0], want_jacobian)) return false;
    const auto count = static_cast<std::size_t>(num_residuals());
    for (std::size_t r = 0; r < count; ++r) residuals[r] = evaluator_.residuals()[begin_ + r];
    if (!want_jacobian) return true;
    const Eigen::MatrixXd& jac = evaluator_.jacobian();
    for (std::size_t r = 0; r < count; ++r)
      for (std::size_t j = 0; j < n_; ++j)  // Ceres wants row-major
        jacobians[0][r * n_ + j] = jac(static_cast<Eigen::Index>(begin_ + r), static_cast<Eigen::Index>(j));
    return true;
  }

 private:
  detail::BatchEvaluator& evaluator_;
  std::size_t begin_, n_;
};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(detail::BatchEvaluator& evaluator, const detail::ParameterSpace& space, const double* x,
                   const std::function<bool(const FitProgress&)>& progress)
      : evaluator_(evaluator), space_(space), x_(x), progress_(progress) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    // Ceres reports a rejected candidate's cost in summary.cost; the current point's is the
    // last accepted one.
    history.push_back(summary.step_is_successful || history.empty() ? summary.cost : history.back());
    if (evaluator_.fatal()) return ceres::SOLVER_ABORT;
    if (evaluator_.cancelled()) {
      cancelled = true;
      return ceres::SOLVER_ABORT;
    }
    if (!progress_) return ceres::SOLVER_CONTINUE;
    try {
      const FitProgress p{summary.iteration, evaluator_.evaluations(), history.back(), space_.toNatural(x_)};
      if (progress_(p)) return ceres::SOLVER_CONTINUE;
      cancelled = true;
    } catch (...) {
      evaluator_.setFatal(std::current_exception());
    }
    return ceres::SOLVER_ABORT;
  }

  std::vector<double> history;
  bool cancelled = false;

 private:
  detail::BatchEvaluator& evaluator_;
  const detail::ParameterSpace& space_;
  const double* x_;  // the parameter block, current with update_state_every_iteration
  const std::function<bool(const FitProgress&)>& progress_;
};

void initLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("wheelset_optimiser");
  });
}

std::unique_ptr<ceres::LossFunction> makeLoss(const LeastSquaresOptions& o) {
  switch (o.loss) {
    case RobustLoss::kHuber: return std::make_unique<ceres::HuberLoss>(o.loss_scale);
    case RobustLoss::kCauchy: return std::make_unique<ceres::CauchyLoss>(o.loss_scale);
    case RobustLoss::kNone: break;
  }
  return nullptr;
}

FitStatus statusOf(const ceres::Solver::Summary& s, const ProgressCallback& cb, const detail::BatchEvaluator& ev) {
  if (ev.cancelled()) return FitStatus::kCancelled;  // whatever Ceres made of the failed evaluations
  switch (s.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS: return FitStatus::kConverged;
    case ceres::NO_CONVERGENCE: return FitStatus::kMaxIterations;
    case ceres::USER_FAILURE: return cb.cancelled ? FitStatus::kCancelled : FitStatus::kFailed;
    case ceres::FAILURE: return ev.lastFailure().empty() ? FitStatus::kFailed : FitStatus::kEvaluationFailed;
  }
  return FitStatus::kFailed;
}

// Identifiability, covariance and correlation at the problem's current point from the loss-corrected Jacobian.
void reportUncertainty(ceres::Problem& problem, const detail::ParameterSpace& space,
                       const LeastSquaresOptions& options, LeastSquaresResult& result) {
  const auto n = static_cast<Eigen::Index>(space.size());
  result.covariance = Eigen::MatrixXd::Constant(n, n, kNaN);
  result.correlation = Eigen::MatrixXd::Constant(n, n, kNaN);
  double cost = 0;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs)) {
    result.message += "; no covariance: the Jacobian at the solution could not be evaluated";
    return;
  }
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[static_cast<std::size_t>(r)]; k < crs.rows[static_cast<std::size_t>(r) + 1]; ++k)
      jacobian(r, crs.cols[static_cast<std::size_t>(k)]) = crs.values[static_cast<std::size_t>(k)];
  Eigen::VectorXd unit(n), dnat(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    unit(i) = space.unit(si, result.parameters[si].value);
    dnat(i) = space.naturalPerInternal(si, result.parameters[si].value);
  }
  const detail::Uncertainty u =
      detail::analyseJacobian(jacobian, unit, options.identifiability_threshold, options.null_space_tolerance);
  result.singular_values = u.singular_values;
  result.rank = u.rank;
  const Eigen::MatrixXd unscaled = dnat.asDiagonal() * u.unscaled * dnat.asDiagonal();  // delta method
  for (Eigen::Index i = 0; i < n; ++i) {
    auto& p = result.parameters[static_cast<std::size_t>(i)];
    p.identifiable = u.identifiable[static_cast<std::size_t>(i)];
    if (!p.identifiable) continue;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!u.identifiable[static_cast<std::size_t>(j)]) continue;
      result.covariance(i, j) = result.residual_variance * unscaled(i, j);
      result.correlation(i, j) = i == j ? 1.0 : unscaled(i, j) / std::sqrt(unscaled(i, i) * unscaled(j, j));
    }
    p.std_dev = std::sqrt(result.covariance(i, i));
  }
}

}  // namespace

LeastSquaresResult fitLeastSquares(const LeastSquaresProblem& problem, const LeastSquaresOptions& options) {
  problem.validate();
  options.validate();
  initLogging();
  const detail::ParameterSpace space(problem.parameters);
  const std::size_t n = space.size(), m = problem.residual_count;
  detail::BatchEvaluator evaluator(problem, space, options.fd_relative_step);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = space.toInternal(i, problem.parameters[i].start);

  LeastSquaresResult result;
  for (std::size_t i = 0; i < n; ++i)
    result.parameters.push_back({problem.parameters[i].name, problem.parameters[i].start, kNaN, false, false});
  const auto ni = static_cast<Eigen::Index>(n);
  result.covariance = result.correlation = Eigen::MatrixXd::Constant(ni, ni, kNaN);
  result.residual_variance = kNaN;

  // The start point first, on its own: a model that cannot be evaluated there is the caller's
  // problem to hear about, not a Ceres "evaluation failed".
  if (!evaluator.evaluate(x.data(), false)) {
    if (evaluator.fatal()) std::rethrow_exception(evaluator.fatal());
    result.status = FitStatus::kEvaluationFailed;
    result.message = "at the start point: " + evaluator.lastFailure();
    result.initial_cost = result.cost = kNaN;
    result.evaluations = evaluator.evaluations();
    result.evaluation_batches = evaluator.batches();
    return result;
  }

  // Declared before the problem, which does not own it: one loss object serves every block.
  const std::unique_ptr<ceres::LossFunction> loss = makeLoss(options);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  // A robust loss acts on a block's squared norm, so it needs one block per residual; without
  // one, a single block of all m rows is cheaper.
  if (loss)
    for (std::size_t i = 0; i < m; ++i)
      ceres_problem.AddResidualBlock(new BatchRowsCost(evaluator, i, 1, n), loss.get(), x.data());
  else
    ceres_problem.AddResidualBlock(new BatchRowsCost(evaluator, 0, m, n), nullptr, x.data());
  for (std::size_t i = 0; i < n; ++i) {
    const int k = static_cast<int>(i);
    if (std::isfinite(space.lower(i))) ceres_problem.SetParameterLowerBound(x.data(), k, space.lower(i));
    if (std::isfinite(space.upper(i))) ceres_problem.SetParameterUpperBound(x.data(), k, space.upper(i));
  }

  ProgressCallback callback(evaluator, space, x.data(), options.progress);
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;  // a few parameters: dense and exact
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.num_threads = 1;  // the batch is where the parallelism is
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.update_state_every_iteration = true;  // the callback reports the current point
  so.callbacks.push_back(&callback);
  std::string invalid;
  if (!so.IsValid(&invalid)) {
    result.status = FitStatus::kFailed;
    result.message = "Ceres rejected the options: " + invalid;
    result.evaluations = evaluator.evaluations();
    result.evaluation_batches = evaluator.batches();
    return result;
  }

  ceres::Solver::Summary summary;
  ceres::Solve(so, &ceres_problem, &summary);
  if (evaluator.fatal()) std::rethrow_exception(evaluator.fatal());

  result.status = statusOf(summary, callback, evaluator);
  result.message = summary.message;
  if (result.status == FitStatus::kEvaluationFailed) result.message += ": " + evaluator.lastFailure();
  result.initial_cost = summary.initial_cost;
  result.cost = summary.final_cost;
  result.cost_history = std::move(callback.history);
  result.iterations = summary.iterations.empty() ? 0 : summary.iterations.back().iteration;
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = result.parameters[i];
    p.value = space.toNatural(i, x[i]);
    const double tol = kAtBoundTolerance * std::max(1.0, std::abs(x[i]));
    p.at_bound = std::abs(x[i] - space.lower(i)) <= tol || std::abs(x[i] - space.upper(i)) <= tol;
  }
  if (evaluator.evaluate(x.data(), false)) result.residuals = evaluator.residuals();  // cached, normally
  if (m > n) result.residual_variance = 2 * result.cost / static_cast<double>(m - n);
  else result.message += "; residual variance and std not defined (m <= n)";
  reportUncertainty(ceres_problem, space, options, result);
  if (evaluator.fatal()) std::rethrow_exception(evaluator.fatal());
  result.evaluations = evaluator.evaluations();
  result.evaluation_batches = evaluator.batches();
  return result;
}

}  // namespace wheelset::optimiser
