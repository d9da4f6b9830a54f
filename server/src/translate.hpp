#pragma once
// Translation between the wheelset.v1 messages and the library's types. No physics here: the
// case is handed to AnalysisCase::fromJson (the library's strict reader and validation), so a
// validation error names the field exactly as the proto message does ("case.<field>").

#include <string>
#include <vector>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/pareto.hpp"
#include "wheelset/optimiser/design_study.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

/// Limits on request sizes (beyond the transport's message-size limit).
inline constexpr int kMaxOutputs = 64;
inline constexpr int kMaxBatchCases = 10000;
inline constexpr int kMaxStudyVariables = 16;
inline constexpr int kMaxStudyCases = 100000;
inline constexpr int kMaxDesignVariables = 16;
inline constexpr int kMaxScenarios = 16;
inline constexpr int kMaxConstraints = 32;
inline constexpr int kMaxOverrides = 1024;

/// The version of the model the server evaluates with (part of every cache key and result).
const std::string& modelVersion();

/// The proto case applied onto `base`: set fields replace the base's, unset ones keep it.
/// Throws ValidationError naming `message_field` + ".<field>", where message_field is the
/// case's place in the request ("case", "cases[3]", "scenarios[0].case", "base_case").
AnalysisCase toCase(const v1::AnalysisCase& m, const AnalysisCase& base = {}, const std::string& message_field = "case");

/// Named outputs, at least one and at most kMaxOutputs; ValidationError naming `field`[i].
std::vector<CaseOutput> toOutputs(const google::protobuf::RepeatedPtrField<std::string>& names,
                                  const std::string& field = "outputs");

/// One case and its outputs: the validated inputs of Evaluate and of a forced-response job.
struct EvaluationSpec {
  AnalysisCase analysis_case;
  std::vector<CaseOutput> outputs;
};
using ForcedSpec = EvaluationSpec;
struct BatchSpec {
  std::vector<AnalysisCase> cases;
  std::vector<CaseOutput> outputs;
};
/// Validated inputs of the quick evaluations (ValidationError naming the field otherwise).
EvaluationSpec toEvaluation(const v1::EvaluateRequest& r);
BatchSpec toBatch(const v1::BatchEvaluateRequest& r);

/// Validated library problems from job requests (ValidationError naming the field otherwise).
optimiser::StudySpec toStudySpec(const v1::StartStudyRequest& r);
optimiser::DesignProblem toDesignProblem(const v1::StartOptimisationRequest& r);
optimiser::DesignOptions toDesignOptions(const v1::StartOptimisationRequest& r);
/// The request's Pareto front (r.has_pareto()): its problem, the output traded and the points.
optimiser::ParetoSpec toParetoSpec(const v1::StartOptimisationRequest& r);
ForcedSpec toForcedSpec(const v1::StartForcedRequest& r);

/// Checks a job request completely (the translation above for its kind).
void validateJobRequest(const v1::JobRequest& r);
v1::JobKind jobKind(const v1::JobRequest& r);


}  // namespace wheelset::server
