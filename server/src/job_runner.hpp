#pragma once
// The job bodies: a study, a design optimisation, a forced response, an analysis (Hopf, fits
// included) from a validated JobRequest to its JobResult. No scheduling and no store state here:
// the caller (JobManager) owns the job's states and records the outcome; this unit only does the
// work, reports progress through the context and stops when the context says so. Kept apart so
// that the same code can run in a worker process (issue 15).

#include <functional>
#include <string>

#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

class JobStore;

/// What a running job sees: cancellation, a sink for its progress events, its threads, where
/// studies go, and the evaluation cache.
struct JobContext {
  /// Polled by the job's loops; true stops the work (the caller records that it stopped early).
  std::function<bool()> cancelled;
  std::function<void(v1::JobEvent)> progress;
  int threads = 0;                // OpenMP threads, 0 = all cores
  std::string mpi_study_command;  // "" = studies in this process
  JobStore* store = nullptr;      // the evaluation cache of studies and forced responses
};

/// Runs the job; throws what the library throws (ValidationError, NumericalError, CancelledError
/// when stopped inside the models with nothing to return, ...). A job stopped at one of its own
/// checks returns what it has (a study's rows so far, an optimisation's best point, a fit's
/// partial report).
v1::JobResult runJob(const v1::JobRequest& request, const JobContext& ctx);

}  // namespace wheelset::server
