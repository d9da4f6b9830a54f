#include "http_guard.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>

namespace wheelset::server {

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

bool isBodyMethod(std::string_view method) {
  return method == "POST" || method == "PUT" || method == "PATCH" || method == "DELETE";
}

}  // namespace

bool isLoopbackHost(std::string_view host, int port) {
  const auto colon = host.rfind(':');
  if (colon == std::string_view::npos) return false;
  if (host.substr(colon + 1) != std::to_string(port)) return false;
  const std::string name = lower(host.substr(0, colon));
  if (name == "localhost" || name == "[::1]") return true;
  in_addr v4{};
  return inet_pton(AF_INET, name.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127;
}

bool isJsonContentType(std::string_view content_type) {
  const auto semicolon = content_type.find(';');
  return lower(trimmed(content_type.substr(0, semicolon))) == "application/json";
}

std::optional<HttpError> guardRequest(const GuardConfig& config, const GuardedRequest& r) {
  if (config.loopback && !(r.host && isLoopbackHost(*r.host, config.port)))
    return HttpError(421, "MISDIRECTED_REQUEST",
                     "the Host header '" + r.host.value_or("") + "' is not this loopback server (127.0.0.1:" +
                         std::to_string(config.port) + ", localhost:" + std::to_string(config.port) + " or [::1]:" +
                         std::to_string(config.port) + ")");
  if (r.origin) {
    const std::string own = std::string(config.tls ? "https://" : "http://") + r.host.value_or("");
    if (!r.host || lower(*r.origin) != lower(own))
      return HttpError(403, "PERMISSION_DENIED",
                       "cross-origin request refused: Origin '" + *r.origin + "' is not this server's (" + own + ")");
  }
  if (isBodyMethod(r.method) && !(r.content_type && isJsonContentType(*r.content_type)))
    return HttpError(415, "UNSUPPORTED_MEDIA_TYPE",
                     r.method + " needs the header 'Content-Type: application/json' (got '" +
                         r.content_type.value_or("") + "')");
  return std::nullopt;
}

const std::vector<std::pair<std::string, std::string>>& securityHeaders() {
  static const std::vector<std::pair<std::string, std::string>> headers = {
      {"X-Content-Type-Options", "nosniff"},
      // No inline scripts (the pages load theirs as files); uPlot and ECharts set inline styles.
      {"Content-Security-Policy", "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:"},
      {"X-Frame-Options", "DENY"},
      {"Referrer-Policy", "no-referrer"},
  };
  return headers;
}

}  // namespace wheelset::server
