#pragma once
// A child program in its own process group, started with posix_spawn (the server is threaded:
// fork without exec could deadlock the child on a lock another thread held), and stopped the
// one way the server stops children: SIGTERM to the group, SIGKILL once the grace has passed.
// Used by the MPI study launcher (mpi_study.cpp) and the job workers (worker_process.cpp).

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace wheelset::server {

/// What one of the child's descriptors becomes: a file opened for it, or a descriptor of ours
/// (dup2'ed; ours should be O_CLOEXEC so that no other child inherits it).
struct ChildFd {
  int child_fd;
  std::string path;  // opened with `flags` when set
  int flags = 0;
  int parent_fd = -1;  // else this descriptor
};

class ChildProcess {
 public:
  using Clock = std::chrono::steady_clock;

  /// Starts `argv` (argv[0] the program's path) with the server's environment and an empty
  /// signal mask (the server blocks SIGTERM in its threads; the child must not); descriptors not
  /// named keep the server's. std::runtime_error naming `what` when it cannot start.
  ChildProcess(std::vector<std::string> argv, const std::vector<ChildFd>& fds, const std::string& what);
  /// Kills the group and reaps the child if it has not been reaped.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// SIGTERM to the group now (once), SIGKILL by escalate() after `grace`.
  void requestStop(Clock::duration grace);
  /// SIGKILL to the group once the grace of requestStop has passed; call it while waiting.
  void escalate();
  bool stopRequested() const { return stop_requested_; }
  /// The wait status once the child has exited (nullopt while it runs); reaps it.
  std::optional<int> poll();
  /// "exit 3", "signal 9 (Killed)": a wait status in words.
  static std::string describe(int status);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  bool stop_requested_ = false;
  bool killed_ = false;
  Clock::time_point kill_at_ = Clock::time_point::max();
};

}  // namespace wheelset::server
