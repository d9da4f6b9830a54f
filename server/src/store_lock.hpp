#pragma once
// One owner per store: an exclusive flock(2) on "<store>.lock", taken before SQLite opens the
// store and held for the owner's lifetime. Two servers on one store would each interrupt the
// other's running jobs at start-up and queue the same QUEUED jobs twice; with the lock the
// second one stops at start-up instead, naming the holder's pid (written into the lock file).
//
// The kernel releases a flock when the last descriptor of its open file goes, so a process that
// dies in any way (SIGKILL included) frees the store; the descriptor is close-on-exec, so a
// child process (an MPI study launcher) never inherits it. The file is left in place: removing
// it would let a newcomer lock a fresh file while an old owner still holds the unlinked one.

#include <stdexcept>
#include <string>

namespace wheelset::server {

/// The store is locked by another process; the message names the lock file and the holder's pid.
class StoreLockedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StoreLock {
 public:
  /// Locks "<store_path>.lock" (created if absent) without waiting. Throws StoreLockedError when
  /// another process holds it, std::runtime_error when the file cannot be opened.
  explicit StoreLock(const std::string& store_path);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;

  static std::string lockPath(const std::string& store_path) { return store_path + ".lock"; }

 private:
  int fd_ = -1;
};

}  // namespace wheelset::server
