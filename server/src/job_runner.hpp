#pragma once
// The job bodies: a study, a design optimisation, a forced response, an analysis (Hopf, fits
// included) from a validated request to its JobResult. No scheduling and no store here: they run
// in a job worker process (worker_main.cpp; MPI studies in the server, which only waits for
// mpirun), report progress through the context and stop when the context says so. The caller
// owns the job's states and records the outcome.
//
// runOptimisation (Ipopt) is in job_optimise.cpp and the rest (Ceres for the fits) in
// job_runner.cpp, so that each worker executable links one of the two (server/CMakeLists.txt).

#include <functional>
#include <string>
#include <vector>

#include "wheelset/optimiser/design_study.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

class EvaluationCache;

/// What a running job sees: cancellation, a sink for its progress events, its threads, where
/// studies go, and the evaluation cache.
struct JobContext {
  /// Polled by the job's loops; true stops the work (the caller records that it stopped early).
  std::function<bool()> cancelled;
  std::function<void(v1::JobEvent)> progress;
  int threads = 0;                   // OpenMP threads, 0 = all cores
  std::string mpi_study_command;     // "" = studies in this process
  EvaluationCache* cache = nullptr;  // studies and forced responses (evaluation.hpp)
};

/// Each throws what the library throws (ValidationError, ConvergenceError, CancelledError when
/// stopped inside the models with nothing to return, ...). A job stopped at one of its own checks
/// returns what it has (a study's rows so far, an optimisation's best point, a fit's partial
/// report).
v1::JobResult runStudy(const v1::StartStudyRequest& r, const JobContext& ctx);
v1::JobResult runForced(const v1::StartForcedRequest& r, const JobContext& ctx);
v1::JobResult runAnalysisJob(const v1::StartAnalysisRequest& r, const JobContext& ctx);
v1::JobResult runOptimisation(const v1::StartOptimisationRequest& r, const JobContext& ctx);

}  // namespace wheelset::server
