#pragma once
// Cooperative cancellation of long computations.
//
// A front-end that may have to stop work (the server: a call past its deadline or whose client
// went away, a cancelled job, a shutdown) makes a CancellationToken and installs it for the work
// on its thread with a CancellationScope. The library's long loops — the RK4 and Dormand–Prince
// steps, the case evaluator, the batch, study and identification loops, the Ipopt and Ceres
// iterations — call checkCancelled(), which throws CancelledError once the token is cancelled,
// its deadline has passed or its probe says so. Without a token nothing ever stops, and the
// check is one thread-local load, free on the hot path.
//
// Why ambient (thread-local) rather than a parameter: the loops sit several layers below the
// front-ends (request → case → evaluator → drive model → integrator), and the physics signatures
// stay as they are; parallelFor and evaluateBatch carry the caller's token into their threads.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace wheelset {

/// Why a computation was stopped: asked to (a cancel, a shutdown, a client that went away) or
/// out of time (its deadline).
enum class CancelCause { kRequested, kDeadline };

/// Thrown by checkCancelled(). Not a ValidationError nor a ConvergenceError: the input was fine
/// and the model would have solved it; the work was stopped from outside.
class CancelledError : public std::runtime_error {
 public:
  CancelledError(CancelCause cause, const std::string& reason, const std::string& where);
  CancelCause cause() const { return cause_; }

 private:
  CancelCause cause_;
};

/// A shared handle: copies refer to the same state, so the owner keeps one to cancel and the
/// work holds another. Thread-safe.
class CancellationToken {
 public:
  using Clock = std::chrono::steady_clock;

  CancellationToken();
  /// A token that is cancelled also whenever `parent` is (e.g. a call's token under the server's
  /// shutdown token).
  static CancellationToken childOf(const CancellationToken& parent);

  /// Stops the work at its next check; the first reason given is kept.
  void cancel(const std::string& reason) const;
  /// The work stops once `deadline` has passed.
  void setDeadline(Clock::time_point deadline, const std::string& reason) const;
  /// Called at each check (from any thread): true stops the work, e.g. "the client went away".
  /// Set before the work starts.
  void setProbe(std::function<bool()> probe, const std::string& reason) const;

  /// True once cancelled (by cancel, the deadline, the probe or the parent).
  bool cancelled() const;
  /// Throws CancelledError naming `where` when cancelled.
  void throwIfCancelled(const char* where) const;

 private:
  struct State;
  explicit CancellationToken(std::shared_ptr<State> state) : state_(std::move(state)) {}
  static bool stopping(const State* state, CancelCause* cause, std::string* reason);
  std::shared_ptr<State> state_;
};

/// Installs a token for the current thread until the scope ends (scopes nest; the previous token
/// is restored). The token must outlive the scope.
class CancellationScope {
 public:
  explicit CancellationScope(const CancellationToken* token);
  ~CancellationScope();
  CancellationScope(const CancellationScope&) = delete;
  CancellationScope& operator=(const CancellationScope&) = delete;

 private:
  const CancellationToken* previous_;
};

/// The token installed on this thread, or nullptr.
const CancellationToken* currentCancellation();

/// Throws CancelledError when this thread's token is cancelled; nothing without a token.
inline void checkCancelled(const char* where) {
  if (const CancellationToken* t = currentCancellation()) t->throwIfCancelled(where);
}

/// Loops whose iterations take microseconds check every kCancellationStride iterations: at about
/// 0.5 µs per RK4 step that is a check every ~0.5 ms, far inside the 100 ms a stopped call has.
inline constexpr long kCancellationStride = 1024;

}  // namespace wheelset
