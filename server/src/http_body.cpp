#include "http_body.hpp"

#include <zlib.h>

#include <stdexcept>

#include "http_request.hpp"

namespace wheelset::server {

namespace {
// Below this a gzip header and the compression time cost more than the bytes saved.
constexpr std::size_t kMinGzipBytes = 1024;
// zlib's windowBits for a gzip (not zlib) wrapper: 15-bit window + 16.
constexpr int kGzipWindowBits = 15 + 16;
constexpr int kZlibMemLevel = 8;  // zlib's default

bool compressible(const std::string& content_type) {
  return content_type.rfind("text/", 0) == 0 || content_type.rfind("application/json", 0) == 0 ||
         content_type.rfind("image/svg+xml", 0) == 0;
}
}  // namespace

bool acceptsGzip(const httplib::Request& req) {
  const auto header = requestHeader(req, "Accept-Encoding");
  if (!header) return false;
  const auto at = header->find("gzip");
  if (at == std::string::npos) return false;
  const auto end = header->find(',', at);
  const std::string item = header->substr(at, end == std::string::npos ? std::string::npos : end - at);
  return item.find("q=0") == std::string::npos || item.find("q=0.") != std::string::npos;
}

std::string gzipped(std::string_view body, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, kGzipWindowBits, kZlibMemLevel, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("zlib: deflateInit2 failed");
  std::string out(deflateBound(&z, body.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(body.data()));
  z.avail_in = static_cast<uInt>(body.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("zlib: deflate did not finish");
  return out;
}

std::shared_ptr<const Body> makeBody(std::string raw, std::string content_type, int level) {
  auto b = std::make_shared<Body>();
  if (raw.size() >= kMinGzipBytes && compressible(content_type)) b->gzip = gzipped(raw, level);
  b->raw = std::move(raw);
  b->content_type = std::move(content_type);
  return b;
}

void setBody(httplib::Response& res, std::shared_ptr<const Body> body, bool accepts_gzip) {
  const bool gzip = accepts_gzip && !body->gzip.empty();
  if (!body->gzip.empty()) res.set_header("Vary", "Accept-Encoding");
  if (gzip) res.set_header("Content-Encoding", "gzip");
  const std::string& bytes = gzip ? body->gzip : body->raw;
  noteStreamedBytes(static_cast<std::int64_t>(bytes.size()));
  if (bytes.empty()) {  // a fixed-length provider of 0 bytes would be sent chunked
    res.set_content("", body->content_type);
    return;
  }
  res.set_content_provider(bytes.size(), body->content_type,
                           [body, gzip](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             const std::string& b = gzip ? body->gzip : body->raw;
                             return sink.write(b.data() + offset, length);
                           });
}

}  // namespace wheelset::server
