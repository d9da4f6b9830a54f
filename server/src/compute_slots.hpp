#pragma once
// A bound on the quick calls that compute at once (Evaluate on a cache miss, BatchEvaluate, the
// analysis RPCs). gRPC's synchronous server runs every call on its own thread; without a bound,
// 50 clients evaluating at once share the cores 50 ways and every call (and the running job) is
// slowed alike. A call waits for a slot in arrival order (first come, first served, so that no
// call waits much longer than the queue ahead of it), checking its deadline and its client; the
// wait is logged with the call.

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <deque>
#include <mutex>

namespace wheelset::server {

class ComputeSlots {
 public:
  /// capacity >= 1 calls computing at once.
  explicit ComputeSlots(int capacity);

  class Slot {
   public:
    explicit Slot(ComputeSlots* owner) : owner_(owner) {}
    Slot(Slot&& o) noexcept : owner_(o.owner_) { o.owner_ = nullptr; }
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    Slot& operator=(Slot&&) = delete;
    ~Slot() {
      if (owner_) owner_->release();
    }

   private:
    ComputeSlots* owner_;
  };

  /// Waits for a free slot; DEADLINE_EXCEEDED (RpcError) when the call's deadline passes or its
  /// client goes first. `waited_ms` receives the time spent waiting.
  Slot acquire(grpc::ServerContext* ctx, double* waited_ms = nullptr);
  int capacity() const { return capacity_; }

 private:
  // A call waiting for a slot; release() hands its slot to the first waiter directly.
  struct Waiter {
    std::condition_variable cv;
    bool admitted = false;
  };
  void release();
  const int capacity_;
  int in_use_ = 0;
  std::deque<Waiter*> waiting_;  // arrival order
  std::mutex mutex_;
};

}  // namespace wheelset::server
