#include "wheelset/numerics/cancellation.hpp"

#include <mutex>

namespace wheelset {

namespace {
thread_local const CancellationToken* current_token = nullptr;
}

CancelledError::CancelledError(CancelCause cause, const std::string& reason, const std::string& where)
    : std::runtime_error(reason + (where.empty() ? "" : " (stopped in " + where + ")")), cause_(cause) {}

struct CancellationToken::State {
  std::atomic<bool> cancelled{false};
  // Deadline as steady-clock ticks; max = none. Atomic so that setDeadline may race a check.
  std::atomic<Clock::rep> deadline{Clock::time_point::max().time_since_epoch().count()};  // none
  std::function<bool()> probe;  // set before the work starts, read-only after
  std::shared_ptr<State> parent;
  mutable std::mutex mutex;  // guards the reasons
  std::string reason, deadline_reason, probe_reason;
};

CancellationToken::CancellationToken() : state_(std::make_shared<State>()) {}

CancellationToken CancellationToken::childOf(const CancellationToken& parent) {
  auto s = std::make_shared<State>();
  s->parent = parent.state_;
  return CancellationToken(std::move(s));
}

void CancellationToken::cancel(const std::string& reason) const {
  std::lock_guard lock(state_->mutex);
  if (state_->cancelled.load()) return;
  state_->reason = reason;
  state_->cancelled.store(true);
}

void CancellationToken::setDeadline(Clock::time_point deadline, const std::string& reason) const {
  std::lock_guard lock(state_->mutex);
  state_->deadline_reason = reason;
  state_->deadline.store(deadline.time_since_epoch().count());
}

void CancellationToken::setProbe(std::function<bool()> probe, const std::string& reason) const {
  std::lock_guard lock(state_->mutex);
  state_->probe = std::move(probe);
  state_->probe_reason = reason;
}

namespace {

constexpr auto kNoDeadline = CancellationToken::Clock::time_point::max().time_since_epoch().count();

}  // namespace

// Whether `state` or an ancestor stops the work; with `cause` and `reason` when asked for.
bool CancellationToken::stopping(const State* state, CancelCause* cause, std::string* reason) {
  for (const State* s = state; s != nullptr; s = s->parent.get()) {
    const Clock::rep d = s->deadline.load(std::memory_order_relaxed);
    const bool requested = s->cancelled.load(std::memory_order_relaxed);
    const bool late = !requested && d != kNoDeadline && Clock::now().time_since_epoch().count() >= d;
    const bool probed = !requested && !late && s->probe && s->probe();
    if (!requested && !late && !probed) continue;
    if (reason) {
      std::lock_guard lock(s->mutex);
      *reason = requested ? s->reason : late ? s->deadline_reason : s->probe_reason;
    }
    if (cause) *cause = late ? CancelCause::kDeadline : CancelCause::kRequested;
    return true;
  }
  return false;
}

bool CancellationToken::cancelled() const { return stopping(state_.get(), nullptr, nullptr); }

void CancellationToken::throwIfCancelled(const char* where) const {
  CancelCause cause = CancelCause::kRequested;
  std::string reason;
  if (stopping(state_.get(), &cause, &reason))
    throw CancelledError(cause, reason.empty() ? "cancelled" : reason, where ? where : "");
}

CancellationScope::CancellationScope(const CancellationToken* token) : previous_(current_token) { current_token = token; }
CancellationScope::~CancellationScope() { current_token = previous_; }

const CancellationToken* currentCancellation() { return current_token; }

}  // namespace wheelset
