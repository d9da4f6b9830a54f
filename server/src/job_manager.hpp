#pragma once
// Jobs: accepted into the store, queued on the bounded executor, each run in a worker process of
// its own (worker_process.hpp: a crash, bad_alloc or OOM kill fails that job only; Ipopt's one
// solve per process holds per job) while the executor's thread relays its events to the store
// and records its outcome; MPI studies run under mpirun (mpi_study.hpp). A cancel or a shutdown
// sends the worker SIGTERM (SIGKILL after kWorkerStopGrace): its token stops the work at the
// models' next check and it returns what it has. A job that completed before the cancel or the
// signal keeps SUCCEEDED.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "budget.hpp"
#include "executor.hpp"
#include "job_store.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset::server {

struct JobManagerOptions {
  int workers = 2;          // concurrent jobs, each in its own worker process
  int queue_capacity = 16;  // jobs waiting for a worker; RESOURCE_EXHAUSTED beyond
  int threads_per_job = 0;  // OpenMP threads inside a job, 0 = all cores
  // Design studies go to this MPI launch command (mpi_study.hpp) when set, e.g.
  // "mpirun -np 8 --hostfile hosts build/clients/mpi/wheelset-mpi-study".
  std::string mpi_study_command;
  ServerLimits limits = ServerLimits::defaults();  // a job over limits.job is refused (budget.hpp)
  // Where wheelset-job-worker and wheelset-optimise-worker are: "" = WHEELSET_WORKER_DIR, else
  // this executable's directory (worker_process.hpp).
  std::string worker_dir = {};
};

class JobManager {
 public:
  JobManager(JobStore& store, const JobManagerOptions& options);
  ~JobManager();  // shutdown()
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  /// After a restart: running jobs become INTERRUPTED, queued ones are queued again.
  /// Returns the ids interrupted.
  std::vector<std::string> recover();

  /// Validates (ValidationError naming the field), stores and queues a job; RpcError
  /// RESOURCE_EXHAUSTED when the queue is full (the job is then not kept), UNAVAILABLE when
  /// shutting down. `owner`: the user starting it ("" on an open server), kept as Job.owner.
  v1::Job start(const v1::JobRequest& request, const std::string& owner, const std::string& rerun_of = "");
  /// NOT_FOUND for an unknown id.
  v1::Job get(const std::string& job_id, bool with_payload = true);
  /// NOT_FOUND, FAILED_PRECONDITION for a finished job. Waits up to kCancelWait for a running
  /// job to stop, and returns the job as it then is.
  v1::Job cancel(const std::string& job_id);
  /// A new job from a finished job's request, owned by `owner` (who re-runs it); FAILED_PRECONDITION if it
  /// is queued or running.
  v1::Job rerun(const std::string& job_id, const std::string& owner);
  /// Deletes a finished job with its events (JobStore::remove: NOT_FOUND, FAILED_PRECONDITION).
  JobStore::Deleted remove(const std::string& job_id);
  /// The store's retention and size bounds (JobStore::applyRetention), logged; run at start-up
  /// (recover) and after each job.
  void applyRetention();

  /// Events after `after`, waiting up to `timeout` for one when there is none yet. `finished`
  /// says that the job is in a final state and every event up to it has been returned.
  /// `seen_generation` (optional, start it at kNoGeneration): the event generation the caller
  /// last read at; while no event has been written since, the store is not read again, so an
  /// idle watcher costs a wait on a condition variable, not a store query per poll.
  std::vector<v1::JobEvent> waitEvents(const std::string& job_id, std::int64_t after, std::chrono::milliseconds timeout,
                                       bool* finished, std::uint64_t* seen_generation = nullptr);
  static constexpr std::uint64_t kNoGeneration = ~std::uint64_t{0};

  /// Stops accepting jobs, interrupts the running ones (they end INTERRUPTED; the queued ones
  /// stay QUEUED in the store for the next start) and waits for the workers.
  void shutdown();
  bool stopping() const { return stopping_; }

  static constexpr std::chrono::milliseconds kCancelWait{2000};

 private:
  struct Flags {
    std::atomic<bool> cancel{false};
    std::atomic<bool> interrupt{false};
    CancellationToken token;  // installed on the job's thread; cancelled by cancel() and shutdown()
  };
  void run(const std::string& job_id);
  // A study for the MPI command runs there, waited for on the job's thread; every other job runs
  // in a worker process (worker_process.hpp).
  bool runsOnMpi(const v1::JobRequest& request) const;
  // The store's side of run() (the end of job_manager.cpp): QUEUED -> RUNNING, false when the
  // job is not to run; the final state, FAILED without the result when that does not fit, kept
  // for a retry when nothing can be written; after each job, the retries and the retention.
  bool beginRun(const std::string& job_id);
  void recordOutcome(const std::string& job_id, v1::JobState state, const std::string& message,
                     const std::string& error, const v1::JobResult* result);
  void recordFinal(const std::string& job_id, v1::JobState state, const std::string& message,
                   const std::string& error, const v1::JobResult* result);
  void afterJob();
  void notify();
  void logTransition(const std::string& job_id, v1::JobState state, const std::string& message);

  JobStore& store_;
  JobManagerOptions options_;
  std::string worker_dir_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t generation_ = 0;  // bumped on every event written
  std::map<std::string, std::shared_ptr<Flags>> running_;
  std::map<std::string, std::string> unrecorded_;  // job id -> why its outcome is not stored yet
  std::atomic<bool> stopping_{false};
  Executor executor_;  // last: its workers stop before the rest is destroyed
};

}  // namespace wheelset::server
