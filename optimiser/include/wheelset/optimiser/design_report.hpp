#pragma once
// A design optimisation's result for people and programs: the JSON `wheelset optimise --json`
// prints and the text it prints otherwise, built from the typed DesignResult alone, so that the
// local run and a server job (whose result comes back as the same DesignResult) print the same.

#include <nlohmann/json.hpp>
#include <string>

#include "wheelset/optimiser/design_optimisation.hpp"

namespace wheelset::optimiser {

/// status, message, objective_output, aggregation, variables, objective {linear, time},
/// scenario_objectives, reference, evaluations, iterations, scenarios (name, weight,
/// in_objective, case), constraints (ConstraintReport), variable_reports, outputs (per scenario:
/// optimum, reference, errors), kkt_residual, findings (the sentences of the text), history.
nlohmann::json designJson(const DesignProblem& p, const DesignResult& r);

/// What a designer reads: the variables next to the reference design, each constraint with its
/// value, slack and whether it is active, the active bounds and constraints with their
/// sensitivities in the user's units, the flat directions, then every output of every scenario.
std::string designText(const DesignProblem& p, const DesignResult& r);

/// The sentences of the findings: one per active constraint or bound (what relaxing it by a
/// step in the user's units gains), one per variable (flat or how much it moves the objective).
std::vector<std::string> designFindings(const DesignProblem& p, const DesignResult& r);

}  // namespace wheelset::optimiser
