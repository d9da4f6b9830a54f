#include "wheelset/continuation/continuation_options.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation {

void ContinuationOptions::validate(const std::string& field) const {
  requireFinite(field + ".parameter_min", parameter_min);
  requireFinite(field + ".parameter_max", parameter_max);
  require(parameter_min < parameter_max, field + ".parameter_max", parameter_max,
          field + ".parameter_max > " + field + ".parameter_min (" + formatValue(parameter_min) + ")");
  requirePositive(field + ".min_step", min_step);
  requirePositive(field + ".initial_step", initial_step);
  requirePositive(field + ".max_step", max_step);
  require(min_step <= initial_step && initial_step <= max_step, field + ".initial_step", initial_step,
          field + ".min_step <= " + field + ".initial_step <= " + field + ".max_step");
  require(max_points >= 2, field + ".max_points", max_points, field + ".max_points >= 2");
  require(max_newton_iterations >= 2, field + ".max_newton_iterations", max_newton_iterations,
          field + ".max_newton_iterations >= 2");
  requirePositive(field + ".newton_tolerance", newton_tolerance);
  requirePositive(field + ".parameter_weight", parameter_weight);
  requirePositive(field + ".locate_tolerance", locate_tolerance);
  require(max_locate_iterations >= 1, field + ".max_locate_iterations", max_locate_iterations,
          field + ".max_locate_iterations >= 1");
  require(direction == 1 || direction == -1, field + ".direction", direction, field + ".direction is +1 or -1");
}

const char* toString(BranchEnd e) {
  switch (e) {
    case BranchEnd::kParameterBound: return "parameter bound";
    case BranchEnd::kMaxPoints: return "maximum number of points";
    case BranchEnd::kStepTooSmall: return "step too small (the corrector failed)";
    case BranchEnd::kClosed: return "closed (back at its start)";
    case BranchEnd::kAtEquilibrium: return "back at an equilibrium (a Hopf point)";
  }
  return "?";
}

}  // namespace wheelset::continuation
