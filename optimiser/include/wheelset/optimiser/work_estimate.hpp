#pragma once
// The work budgets of the optimiser's jobs (case/work_estimate.hpp for one case or analysis):
// a study is its cases, a design optimisation its iteration limit times the points of an
// iteration, a Hopf diagram its free-motion runs. Iterative work is estimated at its limits
// (max_iterations, every start), so for it the estimate bounds the work from above.

#include "wheelset/case/work_estimate.hpp"
#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/pareto.hpp"
#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::optimiser {

/// `field` is how the request names the study ("" for the command line's options).
WorkEstimate estimateStudy(const StudySpec& s, const std::string& case_field = "case");
WorkEstimate estimateDesign(const DesignProblem& p, const DesignOptions& o);
/// A Pareto front: a solve per point (no report), the anchors and the re-solves of local optima.
WorkEstimate estimatePareto(const ParetoSpec& spec, const DesignOptions& o);
WorkEstimate estimateHopf(const AnalysisCase& c, const AnalysisOptions& o, int threads);
/// A fit of `free_parameters` to `residual_rows` measured values, each costing one linearised
/// case evaluation, for at most max_iterations Levenberg-Marquardt iterations.
WorkEstimate estimateFit(const AnalysisCase& c, int free_parameters, int max_iterations, const std::string& field);

}  // namespace wheelset::optimiser
