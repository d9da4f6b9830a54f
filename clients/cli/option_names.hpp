#pragma once
// The library names its fields (forced.time_step, drive.speed, ...); the user typed options
// (--time-step, --speed). An error is reported with both, so it names what the user typed.

#include <string>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

/// The command-line option that sets a library field ("" if none does).
std::string optionForField(const std::string& field);
/// The error with the option the user typed next to the library field, e.g.
/// "Invalid input. --time-step (forced.time_step) = 2e-4. Violated constraint: ...".
ValidationError withOptionName(const ValidationError& e);

}  // namespace wheelset::cli
