// The HTTP gateway's rules that need no server (server/src/http_status.hpp, http_guard.hpp,
// http_static.hpp, http_router.hpp, invalid_field.hpp): every gRPC code's HTTP status and the
// error JSON; the Host, Origin and Content-Type checks; static files only under their
// directory (no "..", no symbolic link out of it) with their content types; 404 and 405 with
// Allow; a field name carried through metadata whatever its bytes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "http_guard.hpp"
#include "http_router.hpp"
#include "http_static.hpp"
#include "http_status.hpp"
#include "invalid_field.hpp"

namespace ws = wheelset::server;
namespace fs = std::filesystem;
using grpc::StatusCode;

TEST(HttpStatus, EveryGrpcCodeHasTheSpecsHttpStatus) {
  const std::vector<std::pair<StatusCode, int>> expected = {
      {StatusCode::OK, 200},          {StatusCode::INVALID_ARGUMENT, 400},    {StatusCode::OUT_OF_RANGE, 400},
      {StatusCode::UNAUTHENTICATED, 401}, {StatusCode::PERMISSION_DENIED, 403}, {StatusCode::NOT_FOUND, 404},
      {StatusCode::FAILED_PRECONDITION, 409}, {StatusCode::ALREADY_EXISTS, 409}, {StatusCode::RESOURCE_EXHAUSTED, 429},
      {StatusCode::CANCELLED, 499},   {StatusCode::UNIMPLEMENTED, 501},       {StatusCode::UNAVAILABLE, 503},
      {StatusCode::DEADLINE_EXCEEDED, 504}, {StatusCode::UNKNOWN, 500},       {StatusCode::ABORTED, 500},
      {StatusCode::INTERNAL, 500},    {StatusCode::DATA_LOSS, 500}};
  for (const auto& [code, http] : expected) EXPECT_EQ(ws::httpStatusOf(code), http) << code;
}

TEST(HttpStatus, TheErrorJsonCarriesCodeStatusMessageAndTheFieldOnlyWhenKnown) {
  const auto with = nlohmann::json::parse(
      ws::errorJson(ws::errorOfStatus(grpc::Status(StatusCode::INVALID_ARGUMENT, "bad speed"), "case.speed_m_s")));
  EXPECT_EQ(with["error"]["code"], "INVALID_ARGUMENT");
  EXPECT_EQ(with["error"]["http_status"], 400);
  EXPECT_EQ(with["error"]["message"], "bad speed");
  EXPECT_EQ(with["error"]["field"], "case.speed_m_s");
  const auto without = nlohmann::json::parse(ws::errorJson(ws::errorOfStatus(grpc::Status(StatusCode::NOT_FOUND, "no job"))));
  EXPECT_EQ(without["error"]["http_status"], 404);
  EXPECT_FALSE(without["error"].contains("field"));
  // Bytes a client sent, echoed: never an exception, always JSON.
  EXPECT_NO_THROW(nlohmann::json::parse(ws::errorJson(ws::HttpError(400, "INVALID_ARGUMENT", "bad \xff byte"))));
}

TEST(HttpGuard, OnLoopbackTheHostMustBeALoopbackNameWithTheServersPort) {
  EXPECT_TRUE(ws::isLoopbackHost("127.0.0.1:8080", 8080));
  EXPECT_TRUE(ws::isLoopbackHost("127.5.6.7:8080", 8080));
  EXPECT_TRUE(ws::isLoopbackHost("localhost:8080", 8080));
  EXPECT_TRUE(ws::isLoopbackHost("LocalHost:8080", 8080));
  EXPECT_TRUE(ws::isLoopbackHost("[::1]:8080", 8080));
  EXPECT_FALSE(ws::isLoopbackHost("127.0.0.1:8081", 8080));
  EXPECT_FALSE(ws::isLoopbackHost("127.0.0.1", 8080));
  EXPECT_FALSE(ws::isLoopbackHost("evil.example:8080", 8080));  // DNS rebinding: the attacker's name
  EXPECT_FALSE(ws::isLoopbackHost("127.0.0.1.evil.example:8080", 8080));
  EXPECT_FALSE(ws::isLoopbackHost("10.0.0.1:8080", 8080));
  const ws::GuardConfig loopback{true, 8080, false};
  const auto refused = ws::guardRequest(loopback, {"GET", std::string("evil.example:8080"), std::nullopt, std::nullopt});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->http_status, 421);
  EXPECT_EQ(ws::guardRequest(loopback, {"GET", std::nullopt, std::nullopt, std::nullopt})->http_status, 421);
  EXPECT_FALSE(ws::guardRequest(loopback, {"GET", std::string("localhost:8080"), std::nullopt, std::nullopt}));
  // Beyond loopback any name reaches the server (TLS and tokens protect it).
  const ws::GuardConfig open{false, 443, true};
  EXPECT_FALSE(ws::guardRequest(open, {"GET", std::string("wheelset.example"), std::nullopt, std::nullopt}));
}

TEST(HttpGuard, AnOriginThatIsNotTheServersOwnIsRefused) {
  const ws::GuardConfig plain{true, 8080, false};
  const std::optional<std::string> host = std::string("127.0.0.1:8080");
  EXPECT_FALSE(ws::guardRequest(plain, {"GET", host, std::string("http://127.0.0.1:8080"), std::nullopt}));
  EXPECT_EQ(ws::guardRequest(plain, {"GET", host, std::string("http://evil.example"), std::nullopt})->http_status, 403);
  EXPECT_EQ(ws::guardRequest(plain, {"GET", host, std::string("null"), std::nullopt})->http_status, 403);
  EXPECT_EQ(ws::guardRequest(plain, {"GET", host, std::string("https://127.0.0.1:8080"), std::nullopt})->http_status, 403);
  const ws::GuardConfig tls{false, 443, true};
  EXPECT_FALSE(ws::guardRequest(tls, {"GET", std::string("wheelset.example"), std::string("https://wheelset.example"),
                                      std::nullopt}));
  EXPECT_EQ(ws::guardRequest(tls, {"GET", std::nullopt, std::string("https://wheelset.example"), std::nullopt})->http_status,
            403);
}

TEST(HttpGuard, ABodyMethodNeedsTheJsonContentType) {
  const ws::GuardConfig c{true, 8080, false};
  const std::optional<std::string> host = std::string("127.0.0.1:8080");
  for (const char* method : {"POST", "DELETE", "PUT", "PATCH"}) {
    EXPECT_EQ(ws::guardRequest(c, {method, host, std::nullopt, std::nullopt})->http_status, 415) << method;
    EXPECT_EQ(ws::guardRequest(c, {method, host, std::nullopt, std::string("text/plain")})->http_status, 415);
    EXPECT_EQ(ws::guardRequest(c, {method, host, std::nullopt, std::string("application/x-www-form-urlencoded")})->http_status,
              415);
    EXPECT_FALSE(ws::guardRequest(c, {method, host, std::nullopt, std::string("application/json")}));
    EXPECT_FALSE(ws::guardRequest(c, {method, host, std::nullopt, std::string("Application/JSON; charset=utf-8")}));
  }
  EXPECT_FALSE(ws::guardRequest(c, {"GET", host, std::nullopt, std::nullopt}));
  EXPECT_FALSE(ws::isJsonContentType("application/jsonp"));
}

TEST(HttpGuard, EverySecurityHeaderIsThere) {
  std::map<std::string, std::string> h(ws::securityHeaders().begin(), ws::securityHeaders().end());
  EXPECT_EQ(h["X-Content-Type-Options"], "nosniff");
  EXPECT_EQ(h["X-Frame-Options"], "DENY");
  EXPECT_EQ(h["Referrer-Policy"], "no-referrer");
  EXPECT_EQ(h["Content-Security-Policy"], "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:");
}

namespace {

class HttpStaticTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() /
            ("wheelset_static_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base_);
    fs::create_directories(base_ / "site" / "vendor");
    write(base_ / "site" / "index.html");
    write(base_ / "site" / "vendor" / "uPlot.iife.min.js");
    write(base_ / "secret.txt");
  }
  void TearDown() override { fs::remove_all(base_); }
  static void write(const fs::path& p) { std::ofstream(p) << "x"; }
  fs::path site() const { return base_ / "site"; }
  fs::path base_;
};

}  // namespace

TEST_F(HttpStaticTest, FilesUnderTheDirectoryAreServedAndTheRootIsIndexHtml) {
  EXPECT_EQ(ws::staticFile(site(), "/"), fs::canonical(site() / "index.html"));
  EXPECT_EQ(ws::staticFile(site(), "/index.html"), fs::canonical(site() / "index.html"));
  EXPECT_EQ(ws::staticFile(site(), "/vendor/uPlot.iife.min.js"), fs::canonical(site() / "vendor" / "uPlot.iife.min.js"));
  EXPECT_FALSE(ws::staticFile(site(), "/missing.js"));
  EXPECT_FALSE(ws::staticFile(site(), "/vendor"));  // a directory is no file
  EXPECT_FALSE(ws::staticFile(site() / "absent", "/index.html"));
}

TEST_F(HttpStaticTest, NoPathLeavesTheDirectory) {
  for (const char* path : {"/../secret.txt", "/vendor/../../secret.txt", "/./index.html", "//index.html", "/vendor/",
                           "/..", "index.html", "/vendor\\..\\index.html", ""})
    EXPECT_FALSE(ws::staticFile(site(), path)) << path;
  EXPECT_FALSE(ws::staticFile(site(), std::string_view("/index.html\0.js", 15)));
}

TEST_F(HttpStaticTest, ASymbolicLinkOutOfTheDirectoryIsRefusedOneWithinIsFollowed) {
  fs::create_symlink(base_ / "secret.txt", site() / "leak.txt");
  fs::create_directory_symlink(base_, site() / "up");
  fs::create_symlink(site() / "index.html", site() / "home.html");
  EXPECT_FALSE(ws::staticFile(site(), "/leak.txt"));
  EXPECT_FALSE(ws::staticFile(site(), "/up/secret.txt"));
  EXPECT_EQ(ws::staticFile(site(), "/home.html"), fs::canonical(site() / "index.html"));
}

TEST(HttpStatic, ContentTypesGoByExtension) {
  EXPECT_EQ(ws::contentTypeOf("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(ws::contentTypeOf("app.js"), "text/javascript; charset=utf-8");  // ES modules need a JavaScript type
  EXPECT_EQ(ws::contentTypeOf("style.css"), "text/css; charset=utf-8");
  EXPECT_EQ(ws::contentTypeOf("LICENSE.txt"), "text/plain; charset=utf-8");
  EXPECT_EQ(ws::contentTypeOf("logo.svg"), "image/svg+xml");
  EXPECT_EQ(ws::contentTypeOf("data.bin"), "application/octet-stream");
}

TEST(HttpRouter, APathWithoutRouteIs404AndAnotherMethodsRouteIs405WithItsMethods) {
  ws::Router router;
  int called = 0;
  const ws::RouteHandler h = [&](const httplib::Request&, httplib::Response&, const std::smatch&) { ++called; };
  router.add("GET", "/api/jobs/([a-z0-9-]+)", h);
  router.add("DELETE", "/api/jobs/([a-z0-9-]+)", h);
  router.add("POST", "/api/jobs/([a-z0-9-]+)/cancel", h);
  const std::string path = "/api/jobs/job-1";
  const auto get = router.find("GET", path);
  ASSERT_NE(get.handler, nullptr);
  EXPECT_EQ(get.groups[1].str(), "job-1");
  EXPECT_NE(router.find("HEAD", path).handler, nullptr);  // HEAD by GET's route
  const auto post = router.find("POST", path);
  EXPECT_EQ(post.handler, nullptr);
  EXPECT_EQ(post.allowed, (std::vector<std::string>{"GET", "DELETE"}));
  const std::string none = "/api/nothing";
  const auto missing = router.find("GET", none);
  EXPECT_EQ(missing.handler, nullptr);
  EXPECT_TRUE(missing.allowed.empty());
}

TEST(InvalidField, AFieldTravelsThroughMetadataWhateverItsBytes) {
  for (const std::string field : {"case.speed_m_s", "options.sample-rate", "overrides[\"k%ey\"]", "naïve\n\x01 key"}) {
    const std::string encoded = ws::encodeMetadataText(field);
    for (const char c : encoded) EXPECT_TRUE(c >= 0x20 && c <= 0x7E) << field;
    EXPECT_EQ(ws::decodeMetadataText(encoded), field);
  }
  EXPECT_EQ(ws::encodeMetadataText("case.speed_m_s"), "case.speed_m_s");  // the usual field unchanged
  EXPECT_EQ(ws::decodeMetadataText("100%"), "100%");                       // a malformed escape kept
}
