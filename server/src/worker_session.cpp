#include "worker_session.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "evaluation.hpp"
#include "job_failure.hpp"
#include "job_frame.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset::server {

namespace {

// Exit codes other than 0: the server names them in the job's error ("exit 3").
constexpr int kExitUsage = 2;       // bad arguments: a server and worker of different builds
// Jobs are batch work beside the quick calls, which people wait for: a worker runs at a lower
// priority, so a busy job queue takes the cores the quick calls leave (scripts/hostile_check.py:
// under hostile jobs the quick calls' p99 stays within 2x of a quiet server).
constexpr int kWorkerNice = 10;
constexpr int kExitBadInput = 3;    // no request, or malformed frames on stdin
constexpr int kExitParentGone = 4;  // the server died before the worker could arrange to follow it
constexpr int kExitOutputGone = 5;  // the server stopped reading (it died or gave up on the job)

// The job's phase, for the race between its end and a SIGTERM.
constexpr int kWorking = 0;
constexpr int kDone = 1;
constexpr int kStopped = 2;

// The test hook's allocation block: large enough to reach any limit in a few dozen steps.
constexpr std::size_t kHookBlockBytes = std::size_t{64} << 20;

struct Arguments {
  std::uint64_t memory_limit_bytes = 0;
  int threads = 0;
  long parent_pid = 0;
};

bool parseArguments(int argc, char** argv, Arguments* a) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    char* end = nullptr;
    const long long v = std::strtoll(argv[i + 1], &end, 10);
    if (end == argv[i + 1] || *end != '\0' || v < 0) return false;
    if (k == "--memory-limit-bytes") a->memory_limit_bytes = static_cast<std::uint64_t>(v);
    else if (k == "--threads") a->threads = static_cast<int>(v);
    else if (k == "--parent-pid") a->parent_pid = static_cast<long>(v);
    else return false;
  }
  return argc % 2 == 1 && a->parent_pid > 0;
}

// The entries the server found in the store for this job's cases (all under the job's one list
// of outputs, so the key is not compared). New values are not kept here: the server stores them
// from the job's result.
class ResolvedCache final : public EvaluationCache {
 public:
  void add(const v1::CaseResult& entry) {
    entries_[entry.case_json()] = std::map<std::string, double>(entry.values().begin(), entry.values().end());
  }
  std::optional<std::map<std::string, double>> lookup(const std::string& case_json, const std::string&) override {
    const auto it = entries_.find(case_json);
    if (it == entries_.end()) return std::nullopt;
    return it->second;
  }
  void store(const std::string&, const std::string&, const std::map<std::string, double>&) override {}

 private:
  std::map<std::string, std::map<std::string, double>> entries_;
};

// Everything written to stdout goes through here: events may come from the job's thread while
// the main thread writes the end.
class Output {
 public:
  void write(FrameKind kind, const std::string& payload) {
    std::lock_guard lock(mutex_);
    if (!writeFrame(STDOUT_FILENO, kind, payload)) std::_Exit(kExitOutputGone);
  }

 private:
  std::mutex mutex_;
};

void runTestHook(const char* hook) {
  if (std::strcmp(hook, "abort") == 0) std::abort();
  if (std::strcmp(hook, "allocate") == 0) {
    std::vector<std::unique_ptr<char[]>> blocks;
    for (;;) blocks.emplace_back(new char[kHookBlockBytes]);  // until std::bad_alloc
  }
}

}  // namespace

int workerMain(int argc, char** argv, const char* name, const WorkerBody& body) {
  Arguments args;
  if (!parseArguments(argc, argv, &args)) {
    std::fprintf(stderr, "%s: usage: %s --memory-limit-bytes N --threads T --parent-pid P (started by wheelset-server)\n",
                 name, name);
    return kExitUsage;
  }
  // Die with the server; if it died already, the worker has been re-parented. (The signal comes
  // when the spawning thread ends: the job's executor thread, which outlives the job.)
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != static_cast<pid_t>(args.parent_pid)) return kExitParentGone;

  // SIGTERM stops the job: blocked here, before any thread starts (OpenMP's included), and
  // taken by the signal thread, which cancels the job's token.
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &term, nullptr);
  // Whether the stop came while the job worked: the signal thread and the end of the work race
  // for it once, so a job whose work finished before the signal keeps its full result (R), and
  // one signalled during its work ends stopped (P) even if its last check came before the signal
  // or the stop was seen only inside the models (an Ipopt evaluation, a fit's residuals).
  static std::atomic<int> phase{kWorking};  // static: the detached thread may outlive this frame
  CancellationToken token;
  std::thread([term, token] {
    int sig = 0;
    sigwait(&term, &sig);
    int working = kWorking;
    if (phase.compare_exchange_strong(working, kStopped)) token.cancel("the job was stopped (SIGTERM)");
  }).detach();

  if (args.memory_limit_bytes > 0) {
    const rlimit limit{args.memory_limit_bytes, args.memory_limit_bytes};
    setrlimit(RLIMIT_AS, &limit);
  }
  setpriority(PRIO_PROCESS, 0, kWorkerNice);  // this process and the threads it starts

  v1::JobRequest request;
  bool has_request = false;
  ResolvedCache cache;
  try {
    while (auto f = readFrame(STDIN_FILENO)) {
      if (f->kind == FrameKind::kRequest) {
        has_request = request.ParseFromString(f->payload);
      } else if (f->kind == FrameKind::kCacheEntry) {
        v1::CaseResult entry;
        if (!entry.ParseFromString(f->payload)) throw FrameError("an unreadable cache entry");
        cache.add(entry);
      } else {
        throw FrameError("an unexpected frame on the worker's input");
      }
    }
  } catch (const FrameError& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return kExitBadInput;
  }
  if (!has_request) {
    std::fprintf(stderr, "%s: no request on stdin\n", name);
    return kExitBadInput;
  }

  Output out;
  JobContext ctx;
  ctx.threads = args.threads;
  ctx.cache = &cache;
  ctx.cancelled = [&] { return token.cancelled(); };
  ctx.progress = [&](const v1::JobEvent& e) { out.write(FrameKind::kEvent, e.SerializeAsString()); };
  std::string end;
  FrameKind end_kind = FrameKind::kFailure;
  try {
    const CancellationScope scope(&token);
    if (const char* hook = std::getenv("WHEELSET_WORKER_TEST_HOOK")) runTestHook(hook);
    const v1::JobResult result = body(request, ctx);
    int working = kWorking;
    end_kind = phase.compare_exchange_strong(working, kDone) ? FrameKind::kResult : FrameKind::kPartialResult;
    end = result.SerializeAsString();
  } catch (...) {
    const Failure f = currentJobFailure(args.memory_limit_bytes);
    end = encodeFailure(f.cls, f.message);
  }
  out.write(end_kind, end);
  return 0;
}

}  // namespace wheelset::server
