#pragma once
// Output pieces shared by `wheelset identify` and `wheelset calibrate`: the live progress line of
// a fit, the JSON of an identification result and its one-line-per-parameter summary.

#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "progress_line.hpp"
#include "wheelset/optimiser/identification.hpp"

namespace wheelset::cli {

/// A finite number, or null.
nlohmann::json finiteOrNull(double v);

/// The progress text of a fit ("iteration i  cost c  evaluations n  (r evaluations/s)"), prefixed
/// by `label` when not empty.
std::string fitProgressText(const ProgressLine& progress, const std::string& label, int iteration, double cost,
                            int evaluations);
/// An IdentificationOptions::progress callback that updates `progress` (never cancels).
std::function<bool(const optimiser::FitProgress&)> fitProgressCallback(ProgressLine& progress, const std::string& label);

/// status, message, parameters {name: {value, std, identifiable, start, lower, upper, log_scale,
/// at_bound}}, correlation {names, matrix}, residuals, cost, initial_cost, cost_history,
/// iterations, evaluations, seconds, singular_values, derived, case (the fitted case).
nlohmann::json identificationJson(const optimiser::IdentificationResult& r);

/// "identification: <status> (...), cost a -> b, ..." and one line per parameter.
void printIdentificationSummary(std::ostream& out, const optimiser::IdentificationResult& r, const std::string& indent = "");

}  // namespace wheelset::cli
