#pragma once
// Per-request helpers of the HTTP gateway: a request's headers and query values, and its log
// line (log.hpp): {"event":"http","method","path" (no query),"status","duration_ms","bytes"}.

#include <httplib.h>

#include <climits>
#include <cstdint>
#include <optional>
#include <string>

namespace wheelset::server {

std::optional<std::string> requestHeader(const httplib::Request& req, const char* name);
std::optional<std::string> requestParam(const httplib::Request& req, const char* name);
/// An integer query value in [lo, hi], `fallback` when absent; HttpError 400 naming it otherwise.
int requestInt(const httplib::Request& req, const char* name, int fallback, int lo, int hi);

/// A JSON answer (never cached: every answer is the service's state now), gzip'd when the request
/// being served accepts it (http_body.hpp).
void sendJson(httplib::Response& res, int status, const std::string& json);

/// The request being served on this thread starts now (httplib serves a connection's requests
/// one after another on one thread).
void startRequestClock(const httplib::Request& req);
/// A streamed answer wrote `bytes` more (the log line's "bytes").
void noteStreamedBytes(std::int64_t bytes);
/// The user the request's calls ran as ("" on an open store), for its log line's "user".
void noteRequestUser(const std::string& name);
/// The log line of the request just answered.
void logRequest(const httplib::Request& req, const httplib::Response& res);

}  // namespace wheelset::server
