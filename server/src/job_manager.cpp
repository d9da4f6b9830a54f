#include "job_manager.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <memory>
#include <optional>
#include <random>

#include "job_cache.hpp"
#include "job_failure.hpp"
#include "job_runner.hpp"
#include "log.hpp"
#include "mpi_study.hpp"
#include "rpc_error.hpp"
#include "translate.hpp"
#include "worker_process.hpp"

namespace wheelset::server {

namespace {

std::string newJobId() {
  static std::mutex m;
  static std::mt19937_64 rng{std::random_device{}()};
  std::lock_guard lock(m);
  char buf[32];
  std::snprintf(buf, sizeof buf, "job-%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

const char* stateName(v1::JobState s) { return v1::JobState_Name(s).c_str(); }

// The workers' directory: the option (--worker-dir), else WHEELSET_WORKER_DIR (the tests, whose
// executables are elsewhere in the build), else next to this executable or in the installed
// libexec directory (defaultWorkerDir).
std::string workerDir(const std::string& option) {
  if (!option.empty()) return option;
  if (const char* env = std::getenv("WHEELSET_WORKER_DIR"); env && *env) return env;
  return defaultWorkerDir();
}

}  // namespace

JobManager::JobManager(JobStore& store, const JobManagerOptions& options)
    : store_(store), options_(options), worker_dir_(workerDir(options.worker_dir)),
      executor_(options.workers, options.queue_capacity) {
  // A worker that died leaves its stdin pipe without a reader: the write must fail (EPIPE), not
  // end the server. Process-wide; children get the default back (child_process.cpp).
  std::signal(SIGPIPE, SIG_IGN);
}

bool JobManager::runsOnMpi(const v1::JobRequest& request) const {
  return request.has_study() && !options_.mpi_study_command.empty() && mpiCanRun(toStudySpec(request.study()));
}

JobManager::~JobManager() { shutdown(); }

void JobManager::notify() {
  {
    std::lock_guard lock(mutex_);
    ++generation_;
  }
  cv_.notify_all();
}

void JobManager::logTransition(const std::string& job_id, v1::JobState state, const std::string& message) {
  logLine({{"event", "job"}, {"job_id", job_id}, {"state", stateName(state)}, {"message", message}});
}

std::vector<std::string> JobManager::recover() {
  const auto interrupted = store_.interruptRunning("the server stopped while the job ran; RerunJob re-runs it");
  for (const auto& id : interrupted) logTransition(id, v1::JOB_STATE_INTERRUPTED, "found running at start-up");
  for (const auto& id : store_.queuedJobs()) {
    executor_.forceSubmit([this, id] { run(id); }, id);
    logTransition(id, v1::JOB_STATE_QUEUED, "queued again at start-up");
  }
  applyRetention();
  return interrupted;
}

v1::Job JobManager::start(const v1::JobRequest& request, const std::string& owner, const std::string& rerun_of) {
  if (stopping_) throw RpcError(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
  validateJobRequest(request);
  checkJobBudget(request, options_.limits);  // estimated before any work: RESOURCE_EXHAUSTED over it
  v1::Job job;
  job.set_job_id(newJobId());
  job.set_kind(jobKind(request));
  job.set_state(v1::JOB_STATE_QUEUED);
  *job.mutable_request() = request;
  job.set_created_unix_ms(nowUnixMs());
  job.set_rerun_of(rerun_of);
  job.set_model_version(modelVersion());
  job.set_owner(owner);
  const std::string id = job.job_id();
  // The place in the queue first, the store after, so that a refused job never appears in the
  // store. A worker may take the task at once: it waits for the insert, and does nothing when
  // the insert failed.
  auto inserted = std::make_shared<std::promise<bool>>();
  const std::shared_future<bool> stored = inserted->get_future().share();
  if (!executor_.trySubmit(
          [this, id, stored] {
            if (stored.get()) run(id);
          },
          id))
    throw RpcError(grpc::StatusCode::RESOURCE_EXHAUSTED,
                   "the job queue is full (" + std::to_string(executor_.capacity()) + " jobs waiting); retry later");
  try {
    job = store_.insert(job);
  } catch (...) {
    executor_.remove(id);
    inserted->set_value(false);
    throw;
  }
  inserted->set_value(true);
  logTransition(id, v1::JOB_STATE_QUEUED, rerun_of.empty() ? "accepted" : "accepted, re-run of " + rerun_of);
  notify();
  return job;
}

v1::Job JobManager::get(const std::string& job_id, bool with_payload) {
  auto j = store_.get(job_id, with_payload);
  if (!j) throw RpcError(grpc::StatusCode::NOT_FOUND, "no job '" + job_id + "'");
  return *j;
}

v1::Job JobManager::cancel(const std::string& job_id) {
  v1::Job j = get(job_id, false);
  if (isTerminal(j.state()))
    throw RpcError(grpc::StatusCode::FAILED_PRECONDITION,
                   "job " + job_id + " is already " + v1::JobState_Name(j.state()) + "; only a queued or running job can be cancelled");
  auto flag = [&] {
    std::lock_guard lock(mutex_);
    auto it = running_.find(job_id);
    if (it == running_.end()) return false;
    it->second->cancel = true;
    it->second->token.cancel("the job was cancelled");
    return true;
  };
  bool flagged = flag();
  if (store_.transition(job_id, {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_CANCELLED, "cancelled before it started")) {
    executor_.remove(job_id);  // its place in the queue is free again (else RESOURCE_EXHAUSTED until a worker skips it)
    logTransition(job_id, v1::JOB_STATE_CANCELLED, "cancelled before it started");
    notify();
  } else {
    flagged = flag() || flagged;  // it may have started between the two looks
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, kCancelWait, [&] { return running_.find(job_id) == running_.end(); });
  }
  (void)flagged;
  return get(job_id);
}

v1::Job JobManager::rerun(const std::string& job_id, const std::string& owner) {
  v1::Job j = get(job_id);
  if (!isTerminal(j.state()))
    throw RpcError(grpc::StatusCode::FAILED_PRECONDITION,
                   "job " + job_id + " is " + v1::JobState_Name(j.state()) + "; only a finished job can be re-run");
  return start(j.request(), owner, job_id);
}

std::vector<v1::JobEvent> JobManager::waitEvents(const std::string& job_id, std::int64_t after,
                                                 std::chrono::milliseconds timeout, bool* finished,
                                                 std::uint64_t* seen_generation) {
  *finished = false;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    std::uint64_t seen;
    {
      std::lock_guard lock(mutex_);
      seen = generation_;
    }
    if (seen_generation == nullptr || *seen_generation != seen) {
      if (seen_generation) *seen_generation = seen;
      const v1::Job j = get(job_id, false);
      const bool final_state = isTerminal(j.state());
      // A watch resumed at or beyond a finished job's last event gets that event again: it
      // carries the final state, which the watcher may not have seen.
      auto events = store_.events(job_id, final_state && after >= j.last_sequence() ? j.last_sequence() - 1 : after);
      if (final_state && (events.empty() ? after >= j.last_sequence() : events.back().sequence() >= j.last_sequence()))
        *finished = true;
      if (!events.empty() || *finished) return events;
    }
    std::unique_lock lock(mutex_);
    if (!cv_.wait_until(lock, deadline, [&] { return generation_ != seen; })) return {};
  }
}

void JobManager::run(const std::string& job_id) {
  if (stopping_) return;  // stays QUEUED in the store: the next start queues it again
  auto flags = std::make_shared<Flags>();
  {
    std::lock_guard lock(mutex_);
    running_[job_id] = flags;
  }
  auto done = [&] {
    {
      std::lock_guard lock(mutex_);
      running_.erase(job_id);
      ++generation_;
    }
    cv_.notify_all();
  };
  if (!beginRun(job_id)) {
    done();  // cancelled while queued, or the start could not be stored (beginRun logs which)
    return;
  }
  // Whether the work stopped short: a job whose work saw no cancellation completed, and keeps
  // SUCCEEDED even when a cancel or the shutdown came after its last step.
  bool stopped_early = false;
  v1::JobState final_state = v1::JOB_STATE_SUCCEEDED;
  std::string message = "succeeded", error;
  std::optional<v1::JobResult> result;
  // The server's own part of the job (the cache lookup of a large study before its worker starts)
  // stops at a cancel too.
  const CancellationScope scope(&flags->token);
  try {
    const v1::JobRequest request = get(job_id).request();
    JobContext ctx;
    ctx.threads = options_.threads_per_job;
    ctx.progress = [&](v1::JobEvent e) {
      store_.appendEvent(job_id, std::move(e));
      notify();
    };
    if (runsOnMpi(request)) {
      // mpirun's own processes do the work; the server only waits for them (mpi_study.hpp).
      ctx.mpi_study_command = options_.mpi_study_command;
      logLine({{"event", "mpi_study"}, {"job_id", job_id}, {"command", ctx.mpi_study_command},
               {"cases", optimiser::studyRowCount(toStudySpec(request.study()))}});
      ctx.cancelled = [&] {
        const bool c = flags->token.cancelled();
        stopped_early = stopped_early || c;
        return c;
      };
      result = runStudy(request.study(), ctx);
    } else {
      ctx.cancelled = [&] { return flags->token.cancelled(); };  // the worker says whether it stopped short
      WorkerOptions w;
      w.worker_dir = worker_dir_;
      w.threads = options_.threads_per_job;
      w.memory_limit_bytes = workerMemoryLimit(estimateJob(request).peak_bytes, options_.threads_per_job);
      WorkerOutcome o = runInWorker(request, cachedEntriesFor(store_, request), ctx, w);
      stopped_early = o.stopped_early;
      if (o.failure) {
        final_state = v1::JOB_STATE_FAILED;
        error = o.failure->message;
      }
      result = std::move(o.result);
      if (result) storeComputedValues(store_, request, *result);
    }
  } catch (...) {
    const Failure f = currentJobFailure();
    if (f.cls == FailureClass::kCancelled) {
      stopped_early = true;  // stopped inside the models: no result
    } else {
      final_state = v1::JOB_STATE_FAILED;
      error = f.message;
    }
  }
  const bool has_result = result && result->kind_case() != v1::JobResult::KIND_NOT_SET;
  if (final_state == v1::JOB_STATE_SUCCEEDED && stopped_early && flags->interrupt) {
    final_state = v1::JOB_STATE_INTERRUPTED;
    error = "the server shut down while the job ran; RerunJob re-runs it";
  } else if (final_state == v1::JOB_STATE_SUCCEEDED && stopped_early) {
    final_state = v1::JOB_STATE_CANCELLED;
    error = "cancelled while running (the result holds what was done)";
  }
  if (final_state != v1::JOB_STATE_SUCCEEDED) message = error;
  recordOutcome(job_id, final_state, message, error, has_result ? &*result : nullptr);
  done();
  afterJob();
}

void JobManager::shutdown() {
  if (stopping_.exchange(true)) return;
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, f] : running_) {
      f->interrupt = true;
      f->token.cancel("the server is shutting down");
    }
  }
  const std::size_t left = executor_.shutdown();
  logLine({{"event", "jobs_stopped"}, {"queued_kept", left}});
  notify();
}

// ---------------------------------------------------------------------------------------------
// The store's side of a run: its start and outcome recorded, every failure acted on (a job never
// stays RUNNING in the store while nothing runs it, short of the store refusing every write), and
// the store's bounds applied after each job.

namespace {

std::string actualState(JobStore& store, const std::string& job_id) {
  try {
    const auto j = store.get(job_id, false);
    return j ? v1::JobState_Name(j->state()) : "deleted";
  } catch (const std::exception& e) {
    return std::string("unreadable: ") + e.what();
  }
}

}  // namespace

bool JobManager::beginRun(const std::string& job_id) {
  std::string why;
  try {
    if (store_.transition(job_id, {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_RUNNING, "running")) {
      logTransition(job_id, v1::JOB_STATE_RUNNING, "running");
      notify();
      return true;
    }
    // Not QUEUED any more: cancelled while it waited (the one other writer of a queued job).
    logLine({{"event", "job"}, {"job_id", job_id}, {"state", actualState(store_, job_id)},
             {"message", "not started: the job is no longer QUEUED"}});
    return false;
  } catch (const RpcError& e) {
    if (e.code() == grpc::StatusCode::NOT_FOUND) {  // deleted after a cancel, before a worker took it
      logLine({{"event", "job"}, {"job_id", job_id}, {"state", "deleted"}, {"message", "not started: the job was deleted"}});
      return false;
    }
    why = e.what();
  } catch (const std::exception& e) {
    why = e.what();
  }
  // The start could not be written (a full store): the job does not run. It is FAILED, saying
  // why; if even that cannot be written it stays QUEUED and is queued again at the next start-up.
  const std::string error = "the store could not record the job's start (" + why + "); RerunJob re-runs it";
  try {
    if (store_.transition(job_id, {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_FAILED, error, &error)) {
      logTransition(job_id, v1::JOB_STATE_FAILED, error);
      notify();
      return false;
    }
  } catch (const std::exception& e) {
    why += "; recording FAILED: " + std::string(e.what());
  }
  logLine({{"event", "job"}, {"job_id", job_id}, {"state", actualState(store_, job_id)},
           {"error", "not started and not recorded (" + why + "); a QUEUED job is queued again at the next start-up"}});
  return false;
}

void JobManager::recordFinal(const std::string& job_id, v1::JobState state, const std::string& message,
                             const std::string& error, const v1::JobResult* result) {
  if (store_.transition(job_id, {v1::JOB_STATE_RUNNING}, state, message, error.empty() ? nullptr : &error, result)) {
    logTransition(job_id, state, message);
    return;
  }
  // Only this worker moves a RUNNING job (and the store has one owner): a different state here is
  // a bug or an outside edit of the store, never silently ignored.
  logLine({{"event", "job"}, {"job_id", job_id}, {"state", actualState(store_, job_id)},
           {"error", "outcome " + v1::JobState_Name(state) + " not recorded: the job is no longer RUNNING"}});
}

void JobManager::recordOutcome(const std::string& job_id, v1::JobState state, const std::string& message,
                               const std::string& error, const v1::JobResult* result) {
  std::string first;
  try {
    recordFinal(job_id, state, message, error, result);
    return;
  } catch (const std::exception& e) {
    first = e.what();
  }
  // The outcome did not fit (a full disk, or a result beyond SQLite's 1e9-byte limit): FAILED,
  // without the result, saying why. The events written so far stay.
  const std::string reason =
      "the outcome (" + v1::JobState_Name(state) +
      (result ? ", a result of " + std::to_string(result->ByteSizeLong()) + " bytes" : std::string()) +
      ") could not be stored: " + first;
  try {
    recordFinal(job_id, v1::JOB_STATE_FAILED, reason, reason, nullptr);
    return;
  } catch (const std::exception& e) {
    logLine({{"event", "job"}, {"job_id", job_id}, {"state", "RUNNING"},
             {"error", reason + "; recording FAILED failed too (" + e.what() +
                           "): retried after the next job; at the next start-up it becomes INTERRUPTED"}});
  }
  std::lock_guard lock(mutex_);
  unrecorded_[job_id] = reason;
}

void JobManager::afterJob() {
  std::map<std::string, std::string> pending;
  {
    std::lock_guard lock(mutex_);
    pending.swap(unrecorded_);
  }
  for (const auto& [id, reason] : pending) {
    try {
      recordFinal(id, v1::JOB_STATE_FAILED, reason, reason, nullptr);
      notify();
    } catch (const std::exception&) {
      std::lock_guard lock(mutex_);
      unrecorded_.emplace(id, reason);  // still not writable: the next job, or the next start-up
    }
  }
  applyRetention();
}

void JobManager::applyRetention() {
  const JobStore::Retention r = store_.applyRetention(nowUnixMs());
  const std::size_t deleted = r.deleted_by_age.size() + r.deleted_by_size.size();
  if (deleted == 0 && !r.over_bound) return;
  constexpr std::size_t kIdsLogged = 20;  // a first start after a long time may delete thousands
  std::vector<std::string> ids = r.deleted_by_age;
  ids.insert(ids.end(), r.deleted_by_size.begin(), r.deleted_by_size.end());
  if (ids.size() > kIdsLogged) ids.resize(kIdsLogged);
  nlohmann::json line = {{"event", "retention"}, {"deleted_by_age", r.deleted_by_age.size()},
                         {"deleted_by_size", r.deleted_by_size.size()}, {"job_ids", ids},
                         {"store_bytes", r.store_bytes}, {"max_store_bytes", store_.options().max_store_bytes}};
  if (r.over_bound) line["warning"] = "the store is over --max-store-mb with no finished job left to delete";
  logLine(std::move(line));
  if (deleted > 0) notify();
}

JobStore::Deleted JobManager::remove(const std::string& job_id) {
  JobStore::Deleted d = store_.remove(job_id);
  logLine({{"event", "job"}, {"job_id", job_id}, {"state", "deleted"},
           {"message", "deleted (was " + v1::JobState_Name(d.job.state()) + ", " + std::to_string(d.events) + " events)"}});
  notify();  // a watcher of it ends (NOT_FOUND)
  return d;
}

}  // namespace wheelset::server
