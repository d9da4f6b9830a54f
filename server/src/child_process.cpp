#include "child_process.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace wheelset::server {

ChildProcess::ChildProcess(std::vector<std::string> argv, const std::vector<ChildFd>& fds, const std::string& what) {
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  for (const ChildFd& f : fds) {
    if (!f.path.empty()) posix_spawn_file_actions_addopen(&files, f.child_fd, f.path.c_str(), f.flags, 0600);
    else posix_spawn_file_actions_adddup2(&files, f.parent_fd, f.child_fd);
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group: a stop reaches the child's children too
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigset_t defaults;  // what the server ignores (SIGPIPE) is the default again in the child
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  const int spawned = posix_spawn(&pid_, args[0], &files, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (spawned != 0) throw std::runtime_error("cannot start " + what + ": " + std::string(strerror(spawned)));
}

ChildProcess::~ChildProcess() {
  if (reaped_) return;
  kill(-pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

void ChildProcess::requestStop(Clock::duration grace) {
  if (stop_requested_) return;
  stop_requested_ = true;
  kill(-pid_, SIGTERM);
  kill_at_ = Clock::now() + grace;
}

void ChildProcess::escalate() {
  if (killed_ || reaped_ || Clock::now() < kill_at_) return;
  kill(-pid_, SIGKILL);
  killed_ = true;
}

std::optional<int> ChildProcess::poll() {
  if (reaped_) return std::nullopt;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return std::nullopt;
  reaped_ = true;
  return status;
}

std::string ChildProcess::describe(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "wait status " + std::to_string(status);
}

}  // namespace wheelset::server
