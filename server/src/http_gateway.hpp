#pragma once
// The dashboard and its JSON API (wheelset-server --http HOST:PORT): an embedded cpp-httplib
// server in the server's process that translates REST/JSON into calls of the gRPC service on
// its in-process channel (http_rpc.hpp), so that every call is authenticated, authorised,
// validated, budgeted and logged exactly as a gRPC client's. The routes are listed in
// http_gateway.cpp; the bounds are the named constants below and in the http_*.hpp files.
//
// Lifecycle: bind() (the port, 0 picks one), start() (a thread serving), beginShutdown()
// (health NOT_SERVING, event streams end), stop() (no new connections; the ones in flight
// finish; joined). One JSON log line per request (log.hpp): {"event":"http",...}.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "http_guard.hpp"
#include "http_rpc.hpp"
#include "http_table_cache.hpp"
#include "tls_credentials.hpp"

// httplib.h stays out of this header: it includes <resolv.h>, whose macro `_res` breaks Eigen's
// headers included after it (main.cpp).
namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace wheelset::server {

class Router;

/// A request body's limit: the gRPC receive limit (result_chunks.hpp), which no larger request
/// could pass anyway.
inline constexpr std::size_t kMaxHttpBodyBytes = 16 << 20;
/// Read and write timeouts of a connection: a client that sends or takes nothing this long is
/// dropped (an event stream writes a heartbeat every 15 s, well within it).
inline constexpr std::chrono::seconds kHttpIoTimeout{30};
/// Requests per kept-alive connection before it is closed (spreads a busy page over threads).
inline constexpr std::size_t kHttpKeepAliveMaxRequests = 100;
/// GET /api/jobs/{id}/result: the largest serialised result answered as JSON (the JSON is about
/// twice that); a study's rows come paged from /table or whole as /study.csv instead.
inline constexpr std::int64_t kMaxResultJsonBytes = 32 << 20;
/// Event streams open at once, at most this share of --max-http-clients: each holds a connection's
/// thread for as long as it is open, and the rest stay free for the page's other requests.
inline constexpr double kEventStreamShareOfClients = 0.75;
/// --max-http-clients: its default and range.
inline constexpr int kDefaultHttpClients = 32;
inline constexpr int kMaxHttpClients = 1024;

struct HttpOptions {
  std::string host;  // as given to --http, brackets of an IPv6 literal removed
  int port = 0;      // 0: a free port
  std::string dashboard_dir;
  bool dashboard_dir_given = false;  // by --dashboard-dir (else the default, defaultDashboardDir())
  int max_clients = kDefaultHttpClients;  // connections served at once (the thread pool)
  bool loopback = true;                   // the address is loopback: Host headers are checked
  TlsFiles tls;                           // cert and key given: HTTPS with them
  std::chrono::duration<double> call_budget{30};  // --max-call-seconds
};

class HttpGateway {
 public:
  /// `channel`: the gRPC server's InProcessChannel (inProcessArguments()).
  HttpGateway(HttpOptions options, std::shared_ptr<grpc::Channel> channel);
  ~HttpGateway();
  HttpGateway(const HttpGateway&) = delete;
  HttpGateway& operator=(const HttpGateway&) = delete;

  /// The in-process channel's arguments (receive limit kGatewayReceiveBytes).
  static grpc::ChannelArguments inProcessArguments();

  /// Binds the address; the port bound. std::runtime_error when it cannot (or the TLS files do not load).
  int bind();
  /// Serves on a thread of its own.
  void start();
  /// Health answers NOT_SERVING; open event streams end at their next wake (within a second).
  void beginShutdown() { shutting_down_ = true; }
  /// Stops accepting, lets requests in flight finish, joins the thread. Idempotent.
  void stop();
  bool shuttingDown() const { return shutting_down_; }
  const std::string& dashboardDir() const { return options_.dashboard_dir; }

 private:
  void addRoutes();
  void addJobRoutes();
  void addStudyRoutes();
  void dispatch(const httplib::Request& req, httplib::Response& res);
  void serveStatic(const httplib::Request& req, httplib::Response& res);
  void serveEvents(const httplib::Request& req, httplib::Response& res, const std::string& job_id);
  /// A study job's table: GetJob first (authorisation, existence, kind), then the cache or the result.
  std::shared_ptr<const StudyTable> studyTableOf(const httplib::Request& req, const std::string& job_id);

  HttpOptions options_;
  RpcClient rpc_;
  GuardConfig guard_;
  std::unique_ptr<Router> router_;
  std::unique_ptr<StudyTableCache> tables_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> shutting_down_{false};
  std::atomic<int> event_streams_{0};  // open now
};

}  // namespace wheelset::server
