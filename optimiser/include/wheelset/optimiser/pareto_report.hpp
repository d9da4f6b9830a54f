#pragma once
// A Pareto front for people and programs: `wheelset pareto`'s JSON, its CSV table (pareto.csv)
// and its text, from the typed ParetoResult alone (the local run and a server job print the same).

#include <nlohmann/json.hpp>
#include <string>

#include "wheelset/case/analysis_report.hpp"
#include "wheelset/optimiser/pareto.hpp"

namespace wheelset::optimiser {

inline constexpr const char* kParetoTable = "pareto";

/// objective, versus, versus_scenario, monotone, evaluations, points (bound, status, message,
/// variables, objective, versus, dominated), scenarios (name, in_objective, case), csv (null
/// until written).
nlohmann::json paretoJson(const ParetoSpec& spec, const ParetoResult& r);
/// One row per point: bound, the two outputs, the variables, status, dominated.
ReportTable paretoTable(const ParetoSpec& spec, const ParetoResult& r);
std::string paretoText(const ParetoSpec& spec, const ParetoResult& r);

}  // namespace wheelset::optimiser
