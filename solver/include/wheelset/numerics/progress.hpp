#pragma once
// Live progress of a long computation, ambient like cancellation (cancellation.hpp): a front-end
// that wants to show it (the CLI's progress line, the server's job events) installs a sink for
// the work on its thread with a ProgressScope; the library's long loops call reportProgress(),
// which is one thread-local load when nobody listens. The scope throttles: the sink hears at most
// one report per min_interval_s of wall time (and every final one, done == total), so a loop may
// report as often as it likes without flooding a terminal or a job store.

#include <chrono>
#include <functional>
#include <string>

namespace wheelset {

struct Progress {
  double done = 0;      // in the loop's own unit (e.g. m/s of speed gained), <= total
  double total = 0;     // > 0
  std::string message;  // what is going on, for a person (e.g. "t = 12.0 s, 42.1 km/h")
};
using ProgressSink = std::function<void(const Progress&)>;

class ProgressScope {
 public:
  explicit ProgressScope(ProgressSink sink, double min_interval_s = 0.2);
  ~ProgressScope();
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;
  /// The installed scope's report (throttled); called through reportProgress.
  void report(const Progress& p);

 private:
  ProgressSink sink_;
  double min_interval_s_;
  std::chrono::steady_clock::time_point last_{};
  bool reported_ = false;
  ProgressScope* previous_;
};

/// True when a sink listens on this thread (so a loop may skip building its message).
bool progressWanted();
/// Reports to this thread's sink, if any; `message` is built only then.
void reportProgress(double done, double total, const std::function<std::string()>& message);

}  // namespace wheelset
