#include "worker_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "child_process.hpp"

// The relative path bindir -> libexecdir (GNUInstallDirs), as clients/cli/helper_program.cpp.
#ifndef WHEELSET_BIN_TO_LIBEXEC
#error "WHEELSET_BIN_TO_LIBEXEC (the relative path bindir -> libexecdir) is set by server/packaging/install.cmake"
#endif

namespace wheelset::server {

namespace {

// How often the job's token is looked at while the worker is quiet.
constexpr int kPollMs = 50;
// One read from the worker's stdout.
constexpr std::size_t kReadBytes = 1 << 16;

// The worker's address space with no work (VmSize, measured: server/README.md, Jobs): the
// libraries mapped (protobuf, Ceres, Ipopt, OpenMP, SuiteSparse, BLAS) and the first malloc arena.
constexpr double kWorkerBaseBytes = 256.0 * (1 << 20);
// Each thread: its 8 MiB stack and a glibc malloc arena, which reserves 64 MiB of address space
// (HEAP_MAX_SIZE on 64-bit) though it touches little of it.
constexpr double kPerThreadBytes = 72.0 * (1 << 20);
// The estimate's peak is of the data the job keeps; allocators round up and copies come and go
// (a result serialised while it is held): twice the estimate, as the budget's check allows a
// factor 2 between estimate and measurement (work_estimate_check: largest factor 1.66).
constexpr double kPeakHeadroom = 2.0;

struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe for the job worker: " + std::string(strerror(errno)));
    read = fds[0];
    write = fds[1];
  }
  ~Pipe() {
    closeRead();
    closeWrite();
  }
  void closeRead() {
    if (read >= 0) ::close(read);
    read = -1;
  }
  void closeWrite() {
    if (write >= 0) ::close(write);
    write = -1;
  }
};

// The request and the cache entries, then end of input. A worker that died already (EPIPE: the
// server ignores SIGPIPE) is seen when its output ends.
void writeInput(int fd, const v1::JobRequest& request, const std::vector<v1::CaseResult>& cache_entries) {
  if (!writeFrame(fd, FrameKind::kRequest, request.SerializeAsString())) return;
  for (const auto& e : cache_entries)
    if (!writeFrame(fd, FrameKind::kCacheEntry, e.SerializeAsString())) return;
}

}  // namespace

std::string workerProgram(const std::string& worker_dir, const v1::JobRequest& request) {
  const char* name = request.kind_case() == v1::JobRequest::kOptimisation ? "wheelset-optimise-worker" : "wheelset-job-worker";
  return (std::filesystem::path(worker_dir) / name).string();
}

std::string ownExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string defaultWorkerDir() {
  const std::filesystem::path own = ownExecutableDir();
  std::error_code ec;
  if (std::filesystem::exists(own / "wheelset-job-worker", ec)) return own.string();  // the build tree
  return (own / WHEELSET_BIN_TO_LIBEXEC / "wheelset").lexically_normal().string();
}

std::uint64_t workerMemoryLimit(double peak_bytes, int threads) {
  const int n = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  // The main thread, the signal thread and the OpenMP threads.
  const double bytes = kWorkerBaseBytes + kPerThreadBytes * (n + 2) + kPeakHeadroom * std::max(0.0, peak_bytes);
  return static_cast<std::uint64_t>(bytes);
}

WorkerOutcome runInWorker(const v1::JobRequest& request, const std::vector<v1::CaseResult>& cache_entries,
                          const JobContext& ctx, const WorkerOptions& options) {
  const std::string program = workerProgram(options.worker_dir, request);
  Pipe in, out;
  ChildProcess child({program, "--memory-limit-bytes", std::to_string(options.memory_limit_bytes), "--threads",
                      std::to_string(options.threads), "--parent-pid", std::to_string(getpid())},
                     {{STDIN_FILENO, "", 0, in.read}, {STDOUT_FILENO, "", 0, out.write}}, "the job worker " + program);
  in.closeRead();
  out.closeWrite();
  writeInput(in.write, request, cache_entries);
  in.closeWrite();

  WorkerOutcome o;
  FrameDecoder decoder;
  bool ended = false;  // the end frame (result or failure) arrived
  std::string malformed;
  std::array<char, kReadBytes> buffer;
  for (;;) {
    if (!child.stopRequested() && ctx.cancelled()) child.requestStop(kWorkerStopGrace);
    child.escalate();
    pollfd p{out.read, POLLIN, 0};
    const int ready = ::poll(&p, 1, kPollMs);
    if (ready < 0 && errno != EINTR) throw std::runtime_error("waiting for the job worker: " + std::string(strerror(errno)));
    if (ready <= 0) continue;
    const ssize_t n = ::read(out.read, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the worker closed its output: it has exited or is exiting
    if (!malformed.empty()) continue;  // drained, not decoded
    decoder.append(std::string_view(buffer.data(), static_cast<std::size_t>(n)));
    try {
      while (auto f = decoder.next()) {
        if (ended) throw FrameError("a frame after the worker's end frame");
        if (f->kind == FrameKind::kEvent) {
          v1::JobEvent e;
          if (!e.ParseFromString(f->payload)) throw FrameError("an unreadable event");
          ctx.progress(std::move(e));
        } else if (f->kind == FrameKind::kResult || f->kind == FrameKind::kPartialResult) {
          v1::JobResult r;
          if (!r.ParseFromString(f->payload)) throw FrameError("an unreadable result");
          o.result = std::move(r);
          o.stopped_early = f->kind == FrameKind::kPartialResult;
          ended = true;
        } else if (f->kind == FrameKind::kFailure) {
          Failure failure = decodeFailure(f->payload);
          if (failure.cls == FailureClass::kCancelled) o.stopped_early = true;
          else o.failure = std::move(failure);
          ended = true;
        } else {
          throw FrameError("an unexpected frame from the worker");
        }
      }
    } catch (const FrameError& e) {
      malformed = e.what();
    }
  }
  if (malformed.empty()) {
    try {
      decoder.finish();
    } catch (const FrameError& e) {
      malformed = e.what();
    }
  }
  // Its output ended: wait for its exit, still escalating a stop.
  std::optional<int> status;
  while (!(status = child.poll())) {
    if (!child.stopRequested() && ctx.cancelled()) child.requestStop(kWorkerStopGrace);
    child.escalate();
    std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
  }
  const bool clean_exit = WIFEXITED(*status) && WEXITSTATUS(*status) == 0;
  if (ended && clean_exit && malformed.empty()) return o;
  // Stopped by us and gone without its end (the grace ran out): a stop with nothing to show.
  if (child.stopRequested() && !ended) {
    WorkerOutcome stopped;
    stopped.stopped_early = true;
    return stopped;
  }
  WorkerOutcome failed;
  std::string why = "the job's worker (" + std::filesystem::path(program).filename().string() + ", pid " +
                    std::to_string(child.pid()) + ") ";
  if (!malformed.empty()) why += "wrote a malformed frame (" + malformed + ") and ended with " + ChildProcess::describe(*status);
  else if (WIFSIGNALED(*status)) why += "was killed by " + ChildProcess::describe(*status);
  else why += "ended with " + ChildProcess::describe(*status) + (ended ? "" : " without a result");
  if (WIFSIGNALED(*status) && WTERMSIG(*status) == SIGKILL)
    why += "; the kernel's out-of-memory killer sends SIGKILL, so the job may have needed more memory than the machine had";
  failed.failure = Failure{FailureClass::kInternal, why};
  return failed;
}

}  // namespace wheelset::server
