// Validation of design-optimisation problems and options, and status names.
#include "wheelset/optimiser/nlp.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string field(std::string_view list, std::size_t i, std::string_view member) {
  return indexedField(list, i) + "." + std::string(member);
}

void validateVariables(const std::vector<Variable>& variables) {
  require(!variables.empty(), "variables.size", 0.0, "at least one variable");
  std::set<std::string> names;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const Variable& v = variables[i];
    if (v.name.empty()) throw ValidationError(field("variables", i, "name"), "\"\"", "the name is not empty");
    if (!names.insert(v.name).second)
      throw ValidationError(field("variables", i, "name"), v.name, "variable names are unique");
    requireFinite(field("variables", i, "lower"), v.lower);
    requireFinite(field("variables", i, "upper"), v.upper);
    requireLess(field("variables", i, "lower"), v.lower, field("variables", i, "upper"), v.upper);
    requireInClosedRange(field("variables", i, "start"), v.start, v.lower, v.upper);
  }
}

void validateConstraints(const std::vector<Constraint>& constraints) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < constraints.size(); ++i) {
    const Constraint& c = constraints[i];
    const std::string lower = field("constraints", i, "lower"), upper = field("constraints", i, "upper");
    if (c.name.empty()) throw ValidationError(field("constraints", i, "name"), "\"\"", "the name is not empty");
    if (!names.insert(c.name).second)
      throw ValidationError(field("constraints", i, "name"), c.name, "constraint names are unique");
    require(!std::isnan(c.lower) && c.lower != kInf, lower, c.lower, lower + " is a number below +inf");
    require(!std::isnan(c.upper) && c.upper != -kInf, upper, c.upper, upper + " is a number above -inf");
    require(c.lower <= c.upper, lower, c.lower, lower + " <= " + upper + " (= " + formatValue(c.upper) + ")");
    require(std::isfinite(c.lower) || std::isfinite(c.upper), lower, c.lower,
            "at least one of " + lower + " and " + upper + " is finite");
  }
}

void validateWeights(const NlpProblem& p) {
  if (p.weights.empty()) return;
  require(p.aggregation == Aggregation::kWeightedMean, "weights.size", static_cast<double>(p.weights.size()),
          "weights are empty unless aggregation is kWeightedMean");
  require(p.weights.size() == p.scenarios, "weights.size", static_cast<double>(p.weights.size()),
          "weights.size == scenarios (= " + std::to_string(p.scenarios) + ") or empty");
  double sum = 0.0;
  for (std::size_t k = 0; k < p.weights.size(); ++k) {
    requireNonNegative(indexedField("weights", k), p.weights[k]);
    sum += p.weights[k];
  }
  require(sum > 0.0, "weights", sum, "sum of weights > 0");
}

}  // namespace

void NlpProblem::validate() const {
  validateVariables(variables);
  validateConstraints(constraints);
  require(scenarios >= 1, "scenarios", static_cast<double>(scenarios), "scenarios >= 1");
  validateWeights(*this);
  require(static_cast<bool>(evaluate), "evaluate", 0.0, "a batch function is given");
}

void NlpOptions::validate() const {
  require(max_iterations >= 0, "max_iterations", max_iterations, "max_iterations >= 0");
  requirePositive("tolerance", tolerance);
  requirePositive("constraint_tolerance", constraint_tolerance);
  requirePositive("complementarity_tolerance", complementarity_tolerance);
  requirePositive("fd_relative_step", fd_relative_step);
  require(fd_relative_step <= 0.1, "fd_relative_step", fd_relative_step, "fd_relative_step <= 0.1");
  require(starts >= 1, "starts", starts, "starts >= 1");
}

std::string_view toString(NlpStatus status) {
  switch (status) {
    case NlpStatus::kSolved: return "solved";
    case NlpStatus::kAcceptable: return "acceptable";
    case NlpStatus::kMaxIterations: return "max_iterations";
    case NlpStatus::kCancelled: return "cancelled";
    case NlpStatus::kInfeasible: return "infeasible";
    case NlpStatus::kEvaluationFailed: return "evaluation_failed";
    case NlpStatus::kFailed: return "failed";
  }
  return "unknown";
}

}  // namespace wheelset::optimiser
