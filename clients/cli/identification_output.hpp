#pragma once
// Output pieces shared by `wheelset identify` and `wheelset calibrate`: the live progress line of
// a fit and the one-line-per-parameter summary of an identification's JSON (the report's, so
// that the local and the --server route print the same).

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "progress_line.hpp"
#include "wheelset/optimiser/identification_report.hpp"

namespace wheelset::cli {

/// A FitMonitor that shows "label  iteration i  cost c  evaluations n  (r evaluations/s)" on
/// `progress` (never cancels).
optimiser::FitMonitor fitMonitor(ProgressLine& progress);

/// "identification: <status> (...), cost a -> b, ..." and one line per parameter, from
/// optimiser::identificationJson's document.
void printIdentificationSummary(std::ostream& out, const nlohmann::json& fit, const std::string& indent = "");

}  // namespace wheelset::cli
