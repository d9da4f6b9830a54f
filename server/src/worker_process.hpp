#pragma once
// The server's side of a job worker (worker_session.hpp is the inside): the worker started with
// posix_spawn in its own process group, the request and the cache entries written to its stdin,
// its frames read on the job's executor thread (events to the store as they come), the stop
// escalated SIGTERM -> SIGKILL, and its end turned into the job's outcome.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "job_frame.hpp"
#include "job_runner.hpp"

namespace wheelset::server {

struct WorkerOptions {
  std::string worker_dir;  // holds wheelset-job-worker and wheelset-optimise-worker
  int threads = 0;         // OpenMP threads of the job
  std::uint64_t memory_limit_bytes = 0;  // the worker's RLIMIT_AS (workerMemoryLimit), 0 = none
};

/// After SIGTERM a worker has this long to write what it has and exit before SIGKILL: the
/// models check their token every ~1 ms and writing a result takes milliseconds; 2 s also stays
/// within JobManager::kCancelWait, so CancelJob usually answers with the final state.
inline constexpr std::chrono::milliseconds kWorkerStopGrace{2000};

struct WorkerOutcome {
  std::optional<v1::JobResult> result;
  bool stopped_early = false;      // the work stopped at a cancel (a partial result, or none)
  std::optional<Failure> failure;  // FAILED with failure->message (never kCancelled here)
};

/// The worker executable for the request's kind (optimisations: wheelset-optimise-worker).
std::string workerProgram(const std::string& worker_dir, const v1::JobRequest& request);
/// The directory of this executable (/proc/self/exe).
std::string ownExecutableDir();
/// Where the workers are when nothing says otherwise: next to this executable (the build tree),
/// else <this executable's directory>/WHEELSET_BIN_TO_LIBEXEC/wheelset, the installed libexecdir
/// relative to bindir (GNUInstallDirs, server/packaging/install.cmake), so that an installed tree
/// works from any prefix.
std::string defaultWorkerDir();
/// The worker's address-space limit for a job whose own peak is `peak_bytes`
/// (estimateJob(request).peak_bytes) on `threads` threads (0 = all cores).
std::uint64_t workerMemoryLimit(double peak_bytes, int threads);

/// Runs the request in a worker. ctx.cancelled is polled (true: SIGTERM, SIGKILL after the
/// grace) and ctx.progress gets each event. A worker killed by a signal, exiting without its
/// end frame or writing malformed frames is a failure naming what happened.
WorkerOutcome runInWorker(const v1::JobRequest& request, const std::vector<v1::CaseResult>& cache_entries,
                          const JobContext& ctx, const WorkerOptions& options);

}  // namespace wheelset::server
