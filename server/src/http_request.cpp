#include "http_request.hpp"

#include <chrono>
#include <cmath>

#include "log.hpp"

namespace wheelset::server {

namespace {
struct RequestClock {
  std::chrono::steady_clock::time_point started{};
  std::int64_t streamed_bytes = 0;
};
thread_local RequestClock t_request;
}  // namespace

std::optional<std::string> requestHeader(const httplib::Request& req, const char* name) {
  if (!req.has_header(name)) return std::nullopt;
  return req.get_header_value(name);
}

std::optional<std::string> requestParam(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) return std::nullopt;
  return req.get_param_value(name);
}

void sendJson(httplib::Response& res, int status, const std::string& json) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(json, "application/json");
}

void startRequestClock() { t_request = RequestClock{std::chrono::steady_clock::now(), 0}; }

void noteStreamedBytes(std::int64_t bytes) { t_request.streamed_bytes += bytes; }

void logRequest(const httplib::Request& req, const httplib::Response& res) {
  const bool timed = t_request.started != std::chrono::steady_clock::time_point{};
  const double ms =
      timed ? std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_request.started).count() : 0.0;
  const std::int64_t bytes = res.body.empty() ? t_request.streamed_bytes : static_cast<std::int64_t>(res.body.size());
  logLine({{"event", "http"}, {"method", req.method}, {"path", req.path}, {"status", res.status},
           {"duration_ms", std::round(ms * 1000) / 1000}, {"bytes", bytes}});
  t_request = RequestClock{};
}

}  // namespace wheelset::server
