#include "compute_slots.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "rpc_error.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset::server {

namespace {
// How often a waiting call looks at its client (a cancelled call has no wake-up of its own).
constexpr std::chrono::milliseconds kClientCheck{50};
}  // namespace

ComputeSlots::ComputeSlots(int capacity) : capacity_(capacity) {
  if (capacity < 1) throw std::invalid_argument("ComputeSlots capacity >= 1");
}

ComputeSlots::Slot ComputeSlots::acquire(grpc::ServerContext* ctx, double* waited_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  if (in_use_ < capacity_ && waiting_.empty()) {
    ++in_use_;
  } else {
    Waiter me;
    waiting_.push_back(&me);
    while (!me.admitted) {
      if (ctx->IsCancelled() || std::chrono::system_clock::now() >= ctx->deadline()) {
        waiting_.erase(std::find(waiting_.begin(), waiting_.end(), &me));
        throw RpcError(grpc::StatusCode::DEADLINE_EXCEEDED, "the call's deadline passed while it waited for a compute slot");
      }
      // The call's own token (service.cpp) also stops the wait: the shutdown cancels it.
      if (const CancellationToken* t = currentCancellation(); t && t->cancelled()) {
        waiting_.erase(std::find(waiting_.begin(), waiting_.end(), &me));
        t->throwIfCancelled("the wait for a compute slot");
      }
      me.cv.wait_for(lock, kClientCheck);
    }
  }
  if (waited_ms) *waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return Slot(this);
}

void ComputeSlots::release() {
  std::lock_guard lock(mutex_);
  if (waiting_.empty()) {
    --in_use_;
    return;
  }
  Waiter* next = waiting_.front();  // the slot passes to it: in_use_ unchanged
  waiting_.pop_front();
  next->admitted = true;
  next->cv.notify_one();
}

}  // namespace wheelset::server
