#pragma once
// Internal: what the optimum means to a designer (DesignResult's report). At the optimum:
//  - the gradients of the objective and of every constraint (central differences, one-sided
//    second order inward at a bound), so that the active constraints and bounds explain the
//    objective's gradient, grad f = sum sigma_i grad c_i, and sigma_i = d(optimal objective) /
//    d(bound i): the Lagrange multipliers in the user's units, found by least squares;
//  - for each variable, its feasible interval with the others held (a scan and bisection of
//    its range), what ends it, and the objective's variation over it (flat or not).

#include <vector>

#include "design_model.hpp"

namespace wheelset::optimiser::detail {

/// Fills out.constraints, out.variable_reports and out.kkt_residual at x (natural units) with
/// x_ref the reference design. Counts its case evaluations in the model.
void analyseOptimum(DesignModel& model, const std::vector<double>& x, const std::vector<double>& x_ref,
                    const NlpOptions& options, DesignResult& out);

/// Every named output of every scenario at the optimum and the reference design, in one batch:
/// the time-domain ones at the objective scenarios when `time_domain` (they re-check the
/// objective), the coexistence margins (cost class bifurcation) only when the objective or a
/// constraint is one of them, the others everywhere.
std::vector<ScenarioOutputs> compareOutputs(DesignModel& model, const std::vector<double>& x,
                                            const std::vector<double>& x_ref, bool time_domain);

}  // namespace wheelset::optimiser::detail
