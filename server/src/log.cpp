#include "log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

#include "job_store.hpp"

namespace wheelset::server {

namespace {
std::mutex log_mutex;
std::atomic<bool> log_enabled{true};
}  // namespace

void setLogEnabled(bool enabled) { log_enabled = enabled; }

void logLine(nlohmann::json record) {
  if (!log_enabled) return;
  record["ts_unix_ms"] = nowUnixMs();
  // Invalid UTF-8 (a client's bytes echoed in a message) is replaced rather than thrown on.
  const std::string line = record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::lock_guard lock(log_mutex);
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

}  // namespace wheelset::server
