// A job request's kind and its complete check (translate.hpp), in the server only: checking
// needs every kind's translation, optimisation (Ipopt's side) and analyses (Ceres's side) both,
// which the job workers must not link together (translate.cpp is linked by both workers).
#include "analysis_translate.hpp"
#include "translate.hpp"

namespace wheelset::server {

v1::JobKind jobKind(const v1::JobRequest& r) {
  switch (r.kind_case()) {
    case v1::JobRequest::kStudy: return v1::JOB_KIND_STUDY;
    case v1::JobRequest::kOptimisation: return v1::JOB_KIND_OPTIMISATION;
    case v1::JobRequest::kForced: return v1::JOB_KIND_FORCED;
    case v1::JobRequest::kAnalysis: return v1::JOB_KIND_ANALYSIS;
    default: return v1::JOB_KIND_UNSPECIFIED;
  }
}

void validateJobRequest(const v1::JobRequest& r) {
  switch (r.kind_case()) {
    case v1::JobRequest::kStudy: (void)toStudySpec(r.study()); return;
    case v1::JobRequest::kOptimisation:
      (void)toDesignProblem(r.optimisation());
      (void)toDesignOptions(r.optimisation());
      if (r.optimisation().has_pareto()) (void)toParetoSpec(r.optimisation());
      return;
    case v1::JobRequest::kForced: (void)toForcedSpec(r.forced()); return;
    case v1::JobRequest::kAnalysis: (void)toAnalysis(r.analysis()); return;
    default: throw ValidationError("request", "empty", "a job request names its kind");
  }
}

}  // namespace wheelset::server
