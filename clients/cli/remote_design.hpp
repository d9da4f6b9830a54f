#pragma once
// `wheelset optimise|study --server`: the design problem (the study) as a StartOptimisation request, and the job's
// events and result back as the library's DesignResult, so that the output is built by the same
// code as the local run's.

#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/design_study.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::cli {

v1::StartOptimisationRequest toRequest(const optimiser::DesignProblem& p, const optimiser::DesignOptions& o);
/// A job event of an optimisation as the optimiser's progress record (x in the variables' order).
optimiser::NlpProgress toProgress(const v1::JobEvent& e, const optimiser::DesignProblem& p);
optimiser::DesignResult fromResult(const v1::OptimisationResult& r, std::vector<optimiser::NlpProgress> history);

/// `wheelset study --server`: the study as a StartStudy request and its result back.
v1::StartStudyRequest toRequest(const optimiser::StudySpec& s);
optimiser::StudyResult fromResult(const v1::StudyResult& r);

}  // namespace wheelset::cli
