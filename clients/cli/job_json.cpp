#include "job_json.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "remote_client.hpp"

namespace wheelset::cli {

namespace {

constexpr double kMillisecondsPerSecond = 1000.0;

double nowUnixMs() {
  return static_cast<double>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count());
}

// "2026-12-17 06:50:12 UTC"; "" for 0 (not yet).
std::string utcTime(std::int64_t unix_ms) {
  if (unix_ms <= 0) return "";
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// "0.35 s", "12.4 s", "3 min 05 s", "2 h 03 min".
std::string humanDuration(double s) {
  char buf[48];
  if (s < 1) std::snprintf(buf, sizeof buf, "%.2f s", std::max(0.0, s));
  else if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

}  // namespace

// Seconds between two instants in milliseconds (to `now` while the second is 0); -1 before the first.
double jobSeconds(std::int64_t from_ms, std::int64_t to_ms) {
  if (from_ms <= 0) return -1;
  return ((to_ms > 0 ? static_cast<double>(to_ms) : nowUnixMs()) - static_cast<double>(from_ms)) / kMillisecondsPerSecond;
}

// When it was created, how long it waited and ran (or has been waiting or running so far).
std::string jobTimes(const v1::Job& j) {
  std::string t = "created " + utcTime(j.created_unix_ms());
  if (j.started_unix_ms() <= 0) {
    if (j.finished_unix_ms() <= 0) t += ", waiting for " + humanDuration(jobSeconds(j.created_unix_ms(), 0));
    return t;
  }
  t += ", waited " + humanDuration(jobSeconds(j.created_unix_ms(), j.started_unix_ms()));
  t += j.finished_unix_ms() > 0 ? ", ran " : ", running for ";
  return t + humanDuration(jobSeconds(j.started_unix_ms(), j.finished_unix_ms()));
}

// A job as users read it: words for its kind and state, times in UTC and durations in seconds
// (null when not yet), without its request and result.
nlohmann::json jobJson(const v1::Job& j) {
  const auto time = [](std::int64_t ms) { return ms > 0 ? nlohmann::json(utcTime(ms)) : nlohmann::json(nullptr); };
  const auto span = [](double s) { return s >= 0 ? nlohmann::json(s) : nlohmann::json(nullptr); };
  nlohmann::json o = {{"job_id", j.job_id()},
                      {"kind", kindName(j.kind())},
                      {"state", stateName(j.state())},
                      {"error_message", j.error_message()},
                      {"created", time(j.created_unix_ms())},
                      {"started", time(j.started_unix_ms())},
                      {"finished", time(j.finished_unix_ms())},
                      {"created_unix_ms", j.created_unix_ms()},
                      {"started_unix_ms", j.started_unix_ms()},
                      {"finished_unix_ms", j.finished_unix_ms()},
                      {"waited_s", span(jobSeconds(j.created_unix_ms(), j.started_unix_ms() > 0 ? j.started_unix_ms()
                                                                                                : j.finished_unix_ms()))},
                      {"ran_s", span(jobSeconds(j.started_unix_ms(), j.finished_unix_ms()))},
                      {"last_sequence", j.last_sequence()},
                      {"rerun_of", j.rerun_of()},
                      {"owner", j.owner()},
                      {"model_version", j.model_version()},
                      {"result_bytes", j.result_bytes()}};
  if (j.request().has_analysis()) o["analysis"] = j.request().analysis().analysis();
  return o;
}

}  // namespace wheelset::cli
