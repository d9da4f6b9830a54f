#pragma once
// Response bodies of the HTTP gateway, never compressed by cpp-httplib itself: Debian's 0.11
// compresses a set_content body with brotli whenever the browser offers it, at brotli's quality 11
// (3.9 s for the 1.1 MB ECharts bundle on this machine, against 0.13 s gzip and 0.015 s none: most
// of a study page's load). A body set here goes out with a fixed length, which httplib leaves as it
// is, and gzip'd here (zlib's fast level) when the client accepts gzip and the body is worth it.

#include <httplib.h>

#include <memory>
#include <string>
#include <string_view>

namespace wheelset::server {

/// The client accepts a gzip'd answer (its Accept-Encoding names gzip without q=0).
bool acceptsGzip(const httplib::Request& req);

/// `body` gzip'd (RFC 1952) at zlib's level `level`.
std::string gzipped(std::string_view body, int level);

/// A body and, when compressing pays, its gzip'd form (shared: a static file's is cached).
struct Body {
  std::string content_type;
  std::string raw;
  std::string gzip;  // empty: send raw
};
/// `raw` as a Body, gzip'd when it is at least kMinGzipBytes of a compressible type.
std::shared_ptr<const Body> makeBody(std::string raw, std::string content_type, int level);

/// Sets `body` as the response: gzip'd (Content-Encoding, Vary) when the client accepts it.
void setBody(httplib::Response& res, std::shared_ptr<const Body> body, bool accepts_gzip);

}  // namespace wheelset::server
