#include "wheelset/numerics/progress.hpp"

namespace wheelset {

namespace {
thread_local ProgressScope* current = nullptr;
}

ProgressScope::ProgressScope(ProgressSink sink, double min_interval_s)
    : sink_(std::move(sink)), min_interval_s_(min_interval_s), previous_(current) {
  current = this;
}

ProgressScope::~ProgressScope() { current = previous_; }

void ProgressScope::report(const Progress& p) {
  const auto now = std::chrono::steady_clock::now();
  const bool final = p.done >= p.total;
  if (reported_ && !final && std::chrono::duration<double>(now - last_).count() < min_interval_s_) return;
  reported_ = true;
  last_ = now;
  if (sink_) sink_(p);
}

bool progressWanted() { return current != nullptr; }

void reportProgress(double done, double total, const std::function<std::string()>& message) {
  if (current == nullptr) return;
  current->report({done, total, message ? message() : std::string()});
}

}  // namespace wheelset
