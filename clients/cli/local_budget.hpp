#pragma once
// The command line's work budget (case/work_estimate.hpp): local work that would not fit this
// machine's memory is refused before it starts (exit 2), naming the options to change.

#include <string>

#include "wheelset/case/work_estimate.hpp"

namespace wheelset::cli {

/// Throws BudgetError when the estimate is over localLimits(); the fields the estimate names are
/// given as the options that set them (case.duration_s -> --duration).
void checkLocalBudget(WorkEstimate e, const std::string& work);

}  // namespace wheelset::cli
