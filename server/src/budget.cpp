#include "budget.hpp"

#include <algorithm>

#include "analysis_translate.hpp"
#include "translate.hpp"
#include "wheelset/optimiser/calibration_report.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/optimiser/identification_report.hpp"
#include "wheelset/optimiser/least_squares.hpp"
#include "wheelset/optimiser/work_estimate.hpp"

namespace wheelset::server {

namespace {

constexpr double kDefaultCallSeconds = 30;
constexpr double kDefaultJobSeconds = 2 * 3600;
constexpr double kDefaultRequestMemoryMb = 4096;
constexpr double kDefaultJobResultMb = 512;
constexpr double kMb = 1 << 20;
// The calibration is a fixed piece of work (the thesis's figures, its stages), about 3-5 s.
constexpr double kCalibrationSeconds = 10;

WorkEstimate estimateAnalysisJob(const v1::StartAnalysisRequest& r) {
  const AnalysisSpec s = toAnalysis(r);
  if (s.optimiser_analysis == optimiser::kHopfAnalysis) return optimiser::estimateHopf(s.analysis_case, s.options, 0);
  if (s.optimiser_analysis == optimiser::kCalibrateAnalysis) return {kCalibrationSeconds, 256 * kMb, 1e6, ""};
  if (s.optimiser_analysis == optimiser::kIdentifyAnalysis) {
    const std::string free = s.options.text("free", "");
    const int parameters = 1 + static_cast<int>(std::count(free.begin(), free.end(), ','));
    return optimiser::estimateFit(s.analysis_case, parameters, s.options.integer("max-iterations", optimiser::LeastSquaresOptions{}.max_iterations),
                                  s.options.field("max-iterations"));
  }
  return estimateAnalysis(s.kind, s.analysis_case, s.options, "request.case");
}

}  // namespace

ServerLimits ServerLimits::defaults() {
  return fromFlags(kDefaultCallSeconds, kDefaultJobSeconds, kDefaultRequestMemoryMb, kDefaultJobResultMb);
}

ServerLimits ServerLimits::fromFlags(double call_seconds, double job_seconds, double memory_mb, double job_result_mb) {
  ServerLimits l;
  l.call = {call_seconds, memory_mb * kMb, kMaxQuickResultBytes, "--max-call-seconds", "--max-request-memory-mb",
            "a quick call's reply is one message: run it as a job (StartAnalysis) for a larger result"};
  l.job = {job_seconds, memory_mb * kMb, job_result_mb * kMb, "--max-job-seconds", "--max-request-memory-mb",
           "--max-job-result-mb"};
  return l;
}

WorkEstimate estimateJob(const v1::JobRequest& r) {
  switch (r.kind_case()) {
    case v1::JobRequest::kStudy: return optimiser::estimateStudy(toStudySpec(r.study()), "base_case");
    case v1::JobRequest::kOptimisation:
      if (r.optimisation().has_pareto())
        return optimiser::estimatePareto(toParetoSpec(r.optimisation()), toDesignOptions(r.optimisation()));
      return optimiser::estimateDesign(toDesignProblem(r.optimisation()), toDesignOptions(r.optimisation()));
    case v1::JobRequest::kForced: {
      const ForcedSpec f = toForcedSpec(r.forced());
      return estimateEvaluation(f.analysis_case, f.outputs, "case");
    }
    case v1::JobRequest::kAnalysis: return estimateAnalysisJob(r.analysis());
    default: return {};
  }
}

void checkJobBudget(const v1::JobRequest& r, const ServerLimits& limits) {
  checkBudget(estimateJob(r), limits.job, "this job");
}

}  // namespace wheelset::server
