// Input checks of the least-squares layer: every error names the field, its value and the rule.
#include <climits>
#include <cmath>
#include <limits>
#include <set>

#include "wheelset/optimiser/least_squares.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void validateParameter(const FitParameter& p, const std::string& f) {
  if (p.name.empty()) throw ValidationError(f + ".name", "\"\"", "a non-empty name");
  requireFinite(f + ".start", p.start);
  require(!std::isnan(p.lower) && p.lower < kInf, f + ".lower", p.lower, f + ".lower < +inf, not NaN");
  require(!std::isnan(p.upper) && p.upper > -kInf, f + ".upper", p.upper, f + ".upper > -inf, not NaN");
  if (p.log_scale)
    require(p.lower > 0 && std::isfinite(p.lower), f + ".lower", p.lower,
            "0 < " + f + ".lower < inf (log_scale fits ln(value))");
  require(p.lower < p.upper, f + ".lower", p.lower,
          f + ".lower < " + f + ".upper (= " + formatValue(p.upper) + "); a fixed value is not a fit parameter");
  require(p.start >= p.lower && p.start <= p.upper, f + ".start", p.start,
          f + ".lower (= " + formatValue(p.lower) + ") <= " + f + ".start <= " + f + ".upper (= " +
              formatValue(p.upper) + ")");
  requireNonNegative(f + ".scale", p.scale);
}

}  // namespace

void LeastSquaresProblem::validate() const {
  require(!parameters.empty(), "parameters.size()", 0, "at least one parameter");
  std::set<std::string> names;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const std::string f = indexedField("parameters", i);
    validateParameter(parameters[i], f);
    if (!names.insert(parameters[i].name).second)
      throw ValidationError(f + ".name", "\"" + parameters[i].name + "\"", "parameter names are unique");
  }
  require(residual_count > 0 && residual_count <= static_cast<std::size_t>(INT_MAX), "residual_count",
          static_cast<double>(residual_count), "0 < residual_count <= INT_MAX");
  require(residual_names.empty() || residual_names.size() == residual_count, "residual_names.size()",
          static_cast<double>(residual_names.size()),
          "0 or residual_count (= " + std::to_string(residual_count) + ")");
  if (!evaluate) throw ValidationError("evaluate", "empty", "a batch residual function is given");
}

void LeastSquaresOptions::validate() const {
  requirePositive("loss_scale", loss_scale);
  require(max_iterations >= 1, "max_iterations", max_iterations, "max_iterations >= 1");
  requireNonNegative("function_tolerance", function_tolerance);
  requireNonNegative("parameter_tolerance", parameter_tolerance);
  requireInOpenRange("fd_relative_step", fd_relative_step, 0, 1);
  requireInOpenRange("identifiability_threshold", identifiability_threshold, 0, 1);
  requireInOpenRange("null_space_tolerance", null_space_tolerance, 0, 1);
}

std::string_view toString(FitStatus status) {
  switch (status) {
    case FitStatus::kConverged: return "converged";
    case FitStatus::kMaxIterations: return "max_iterations";
    case FitStatus::kCancelled: return "cancelled";
    case FitStatus::kEvaluationFailed: return "evaluation_failed";
    case FitStatus::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace wheelset::optimiser
