#pragma once
// What stops every task of a parallel loop (parallelFor, evaluateBatch): the caller's
// cancellation, whose first CancelledError is kept, or running out of memory, which is the
// process's state, not one task's (under a job worker's memory limit the job then fails "out of
// memory"). The tasks not yet begun are skipped; after the loop, rethrow() raises the cause.

#include <atomic>
#include <mutex>
#include <new>
#include <optional>

#include "wheelset/numerics/cancellation.hpp"

namespace wheelset::optimiser::detail {

class LoopStop {
 public:
  bool stopped() const { return stopped_.load(); }
  /// Runs body unless the loop is stopped; true when it ran to its end. A cancellation or a
  /// bad_alloc stops the loop (false); any other exception is the task's own and propagates.
  template <class Body>
  bool run(Body&& body) {
    if (stopped()) return false;
    try {
      body();
      return true;
    } catch (const CancelledError& e) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!cancelled_) cancelled_.emplace(e);
    } catch (const std::bad_alloc&) {
      out_of_memory_ = true;
    }
    stopped_ = true;
    return false;
  }
  /// After the loop: out of memory first (nothing else can be relied on then), else the
  /// cancellation; nothing when the loop was not stopped.
  void rethrow() const {
    if (out_of_memory_) throw std::bad_alloc();
    if (cancelled_) throw *cancelled_;
  }

 private:
  std::atomic<bool> stopped_{false}, out_of_memory_{false};
  std::mutex mutex_;
  std::optional<CancelledError> cancelled_;
};

}  // namespace wheelset::optimiser::detail
