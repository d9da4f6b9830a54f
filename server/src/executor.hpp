#pragma once
// A bounded executor: N worker threads and a queue of at most `capacity` tasks waiting for a busy
// worker (a task an idle worker takes at once is not counted). Jobs
// run here, never on RPC threads. trySubmit refuses a task when the queue is full (the service
// answers RESOURCE_EXHAUSTED); force-submitted tasks (jobs re-queued after a restart, already
// accepted) may exceed the capacity. A waiting task submitted with a key can be removed (a
// cancelled queued job gives its place back).

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace wheelset::server {

class Executor {
 public:
  Executor(int workers, int capacity);
  ~Executor();  // shutdown()
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// false: the queue is full (or the executor is shut down); the task is not kept.
  bool trySubmit(std::function<void()> task, std::string key = {});
  /// Queues regardless of the capacity (false only after shutdown).
  bool forceSubmit(std::function<void()> task, std::string key = {});
  /// Drops the waiting task(s) submitted with `key` (non-empty); false when none was waiting
  /// (e.g. a worker has taken it already).
  bool remove(const std::string& key);
  /// Stops accepting tasks, drops the waiting ones (returns how many), waits for the running ones.
  std::size_t shutdown();

  std::size_t queued() const;
  std::size_t running() const;
  int workers() const { return static_cast<int>(threads_.size()); }
  int capacity() const { return capacity_; }

 private:
  struct Task {
    std::string key;
    std::function<void()> run;
  };
  bool submit(Task task, bool force);
  void work();

  const int capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Task> queue_;
  std::size_t running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace wheelset::server
