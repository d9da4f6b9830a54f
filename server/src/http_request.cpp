#include "http_request.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "http_body.hpp"
#include "http_status.hpp"
#include "log.hpp"

namespace wheelset::server {

namespace {
struct RequestClock {
  std::chrono::steady_clock::time_point started{};
  std::int64_t streamed_bytes = 0;
  bool accepts_gzip = false;
  std::optional<std::string> user;  // set once a call of the request is authenticated
};
// A JSON answer is made once and sent once: zlib's fastest level (a 5000-row sample, ~0.5 MB, in
// a few milliseconds) rather than its smallest.
constexpr int kJsonGzipLevel = 1;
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

int requestInt(const httplib::Request& req, const char* name, int fallback, int lo, int hi) {
  const auto text = requestParam(req, name);
  if (!text) return fallback;
  try {
    std::size_t used = 0;
    const long long v = std::stoll(*text, &used);
    if (!text->empty() && !std::isspace(static_cast<unsigned char>(text->front())) && used == text->size() && v >= lo && v <= hi)
      return static_cast<int>(v);
  } catch (...) {
  }
  throw HttpError(400, "INVALID_ARGUMENT",
                  std::string(name) + " is an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got '" + *text + "'",
                  name);
}

void sendJson(httplib::Response& res, int status, const std::string& json) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  setBody(res, makeBody(json, "application/json", kJsonGzipLevel), t_request.accepts_gzip);
}

void startRequestClock(const httplib::Request& req) {
  t_request = RequestClock{std::chrono::steady_clock::now(), 0, acceptsGzip(req), std::nullopt};
}

void noteStreamedBytes(std::int64_t bytes) { t_request.streamed_bytes += bytes; }

void noteRequestUser(const std::string& name) { t_request.user = name; }

void logRequest(const httplib::Request& req, const httplib::Response& res) {
  const bool timed = t_request.started != std::chrono::steady_clock::time_point{};
  const double ms =
      timed ? std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_request.started).count() : 0.0;
  const std::int64_t bytes = res.body.empty() ? t_request.streamed_bytes : static_cast<std::int64_t>(res.body.size());
  nlohmann::json line = {{"event", "http"}, {"method", req.method}, {"path", req.path}, {"status", res.status},
                         {"duration_ms", std::round(ms * 1000) / 1000}, {"bytes", bytes}};
  if (t_request.user) line["user"] = *t_request.user;
  logLine(std::move(line));
  t_request = RequestClock{};
}

}  // namespace wheelset::server
