// The gateway's own compression (http_body.hpp): gzip that zlib inflates back to the same bytes,
// and the Accept-Encoding rule.
#include <gtest/gtest.h>
#include <zlib.h>

#include <string>

#include "http_body.hpp"

namespace wheelset::server {
namespace {

std::string inflated(const std::string& gz) {
  z_stream z{};
  constexpr int kGzipOnly = 15 + 16;  // windowBits: a gzip wrapper, not zlib's
  EXPECT_EQ(inflateInit2(&z, kGzipOnly), Z_OK);
  std::string out(1 << 20, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(gz.data()));
  z.avail_in = static_cast<uInt>(gz.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(inflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  inflateEnd(&z);
  return out;
}

httplib::Request withAcceptEncoding(const std::string& value) {
  httplib::Request r;
  r.headers.emplace("Accept-Encoding", value);
  return r;
}

TEST(HttpBody, GzipInflatesToTheSameBytes) {
  std::string json = "{\"rows\":[";
  for (int k = 0; k < 2000; ++k) {
    json += '[';
    json += std::to_string(k);
    json += ",1.5e7,0.05,668.36],";
  }
  json += "[]]}";
  for (int level : {1, 9}) {
    const std::string gz = gzipped(json, level);
    EXPECT_LT(gz.size(), json.size() / 4) << "level " << level;  // repetitive JSON shrinks well
    EXPECT_EQ(inflated(gz), json) << "level " << level;
  }
}

TEST(HttpBody, SmallOrBinaryBodiesAreNotCompressed) {
  EXPECT_TRUE(makeBody("{\"status\":\"SERVING\"}", "application/json", 1)->gzip.empty());
  EXPECT_TRUE(makeBody(std::string(4096, 'x'), "image/png", 1)->gzip.empty());
  EXPECT_FALSE(makeBody(std::string(4096, 'x'), "text/javascript; charset=utf-8", 1)->gzip.empty());
}

TEST(HttpBody, AcceptEncodingNamesGzipWithoutQZero) {
  EXPECT_TRUE(acceptsGzip(withAcceptEncoding("gzip, deflate, br, zstd")));  // Chromium's
  EXPECT_TRUE(acceptsGzip(withAcceptEncoding("br;q=1.0, gzip;q=0.5")));
  EXPECT_FALSE(acceptsGzip(withAcceptEncoding("br")));
  EXPECT_FALSE(acceptsGzip(withAcceptEncoding("gzip;q=0, br")));
  EXPECT_FALSE(acceptsGzip(httplib::Request{}));
}

}  // namespace
}  // namespace wheelset::server
