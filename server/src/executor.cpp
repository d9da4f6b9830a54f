#include "executor.hpp"

#include <algorithm>
#include <stdexcept>

namespace wheelset::server {

Executor::Executor(int workers, int capacity) : capacity_(capacity) {
  if (workers < 1) throw std::invalid_argument("executor: workers >= 1");
  if (capacity < 0) throw std::invalid_argument("executor: capacity >= 0");
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

Executor::~Executor() { shutdown(); }

bool Executor::trySubmit(std::function<void()> task, std::string key) {
  return submit({std::move(key), std::move(task)}, false);
}
bool Executor::forceSubmit(std::function<void()> task, std::string key) {
  return submit({std::move(key), std::move(task)}, true);
}

bool Executor::remove(const std::string& key) {
  if (key.empty()) return false;
  std::lock_guard lock(mutex_);
  const auto before = queue_.size();
  queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const Task& t) { return t.key == key; }), queue_.end());
  return queue_.size() != before;
}

bool Executor::submit(Task task, bool force) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    // A task an idle worker will take at once does not wait: `capacity` bounds the tasks that
    // wait for a busy worker (so --queue 0 means "run now or refuse", not "refuse everything").
    const std::size_t idle = threads_.size() - running_;
    if (!force && queue_.size() >= static_cast<std::size_t>(capacity_) + idle) return false;
    queue_.push_back(std::move(task));
  }
  cv_.notify_one();
  return true;
}

std::size_t Executor::shutdown() {
  std::size_t dropped = 0;
  {
    std::lock_guard lock(mutex_);
    if (!stopping_) {
      stopping_ = true;
      dropped = queue_.size();
      queue_.clear();
    }
  }
  cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  return dropped;
}

std::size_t Executor::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t Executor::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

void Executor::work() {
  for (;;) {
    Task task;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_ && queue_.empty()) return;
      task = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    try {
      task.run();
    } catch (...) {
      // A task reports its own failures (the job manager records them); nothing escapes a worker.
    }
    std::lock_guard lock(mutex_);
    --running_;
  }
}

}  // namespace wheelset::server
