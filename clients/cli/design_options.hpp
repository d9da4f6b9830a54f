#pragma once
// Parsing of the design-study and optimisation options: --variable NAME=LO:HI[:LEVELS],
// --scenario FIELD=VALUE[;FIELD=VALUE...], --constraint OUTPUT<=VALUE | OUTPUT>=VALUE.

#include <string>
#include <vector>

#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::cli {

/// NAME=LO:HI or NAME=LO:HI:LEVELS (levels for a grid study).
optimiser::StudyVariable parseVariable(const std::string& text);
/// A scenario: the base case with case fields set from FIELD=VALUE items (JSON values, or text).
optimiser::Scenario parseScenario(const std::string& text, const AnalysisCase& base);
/// OUTPUT<=VALUE or OUTPUT>=VALUE.
optimiser::OutputBound parseConstraint(const std::string& text);

}  // namespace wheelset::cli
