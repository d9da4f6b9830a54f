#pragma once
// What every HTTP request must pass before a route sees it (http_gateway.hpp), and the security
// headers on every response.
//
// - DNS rebinding: on a loopback address the Host header must be a loopback name (a literal
//   127.x.y.z, localhost, [::1]) with the server's port, else 421 (a page of another site that
//   made its name resolve to 127.0.0.1 sends its own name).
// - Cross-site requests: an Origin header that is present and is not the server's own origin
//   (scheme://Host) is refused, 403.
// - CSRF: a request with a body method (POST, PUT, PATCH, DELETE) must say
//   `Content-Type: application/json`, else 415: a cross-site form cannot send it without a CORS
//   preflight, which is never answered.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "http_status.hpp"

namespace wheelset::server {

struct GuardConfig {
  bool loopback = true;  // the --http address is loopback (main.cpp's isLoopback)
  int port = 0;          // the port bound
  bool tls = false;      // https
};

/// The headers of a request the guard looks at (std::nullopt: absent).
struct GuardedRequest {
  std::string method;
  std::optional<std::string> host, origin, content_type;
};

/// std::nullopt when the request may go on, else the error to answer.
std::optional<HttpError> guardRequest(const GuardConfig& config, const GuardedRequest& request);

/// `host` (a Host header) is a loopback name with `port`: "127.0.0.1:8080", "localhost:8080",
/// "[::1]:8080" (names case-insensitive).
bool isLoopbackHost(std::string_view host, int port);
/// The media type of a Content-Type header is application/json (parameters and case ignored).
bool isJsonContentType(std::string_view content_type);

/// The security headers of every response: nosniff, the content security policy (no inline
/// scripts; inline styles for the plots), no framing, no referrer.
const std::vector<std::pair<std::string, std::string>>& securityHeaders();

}  // namespace wheelset::server
