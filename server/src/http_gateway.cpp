#include "http_gateway.hpp"

#include <httplib.h>

#include <google/protobuf/dynamic_message.h>
#include <nlohmann/json.hpp>

#include "http_body.hpp"
#include "http_request.hpp"
#include "http_router.hpp"
#include "http_static.hpp"

// The routes (the JSON ones answer errors as http_status.hpp's JSON):
//   GET    /api/health                      {"status":"SERVING"} (no call; 503 NOT_SERVING while stopping)
//   GET    /api/model-info                  GetModelInfo
//   POST   /api/rpc/{Method}                any unary method by name, the body its request's JSON
//   GET    /api/jobs?state=&kind=&owner=&page_size=&page_token=&with_payload=    ListJobs
//   POST   /api/jobs                        a JobRequest: StartStudy|StartOptimisation|StartForced|StartAnalysis, 201
//   GET    /api/jobs/{id}                   GetJob
//   DELETE /api/jobs/{id}                   DeleteJob
//   POST   /api/jobs/{id}/cancel            CancelJob
//   POST   /api/jobs/{id}/rerun             RerunJob, 201
//   GET    /api/jobs/{id}/events[?after=N]  WatchJob as Server-Sent Events (http_events.hpp)
//   GET    /api/jobs/{id}/result            the JobResult (GetJobResult), 413 over kMaxResultJsonBytes
//   GET    /api/jobs/{id}/table?offset=&limit=&sort=&order=&filter=COL:LO:HI&failed=   a study's rows, a page
//   GET    /api/jobs/{id}/table/sample?max_rows=  (+ the same sort, filter, failed)    evenly spaced rows
//   GET    /api/jobs/{id}/study.csv         the study's CSV, streamed (http_study_routes.cpp)
//   GET    anything else                    the dashboard's files (http_static.hpp)

namespace wheelset::server {

namespace {

void sendError(httplib::Response& res, const HttpError& e) { sendJson(res, e.http_status, errorJson(e)); }

// The name httplib's own refusals (before any route) get in the error JSON.
std::string codeOfHttpStatus(int status) {
  switch (status) {
    case 400: return "INVALID_ARGUMENT";
    case 404: return "NOT_FOUND";
    case 413: return "PAYLOAD_TOO_LARGE";
    case 414: return "URI_TOO_LONG";
    case 416: return "RANGE_NOT_SATISFIABLE";
    default: return "INTERNAL";
  }
}

}  // namespace

grpc::ChannelArguments HttpGateway::inProcessArguments() {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(kGatewayReceiveBytes);
  return args;
}

HttpGateway::HttpGateway(HttpOptions options, std::shared_ptr<grpc::Channel> channel)
    : options_(std::move(options)), rpc_(std::move(channel), options_.call_budget), router_(std::make_unique<Router>()),
      tables_(std::make_unique<StudyTableCache>()) {
  guard_.loopback = options_.loopback;
  guard_.tls = options_.tls.enabled();
  if (options_.tls.enabled())
    server_ = std::make_unique<httplib::SSLServer>(options_.tls.cert.c_str(), options_.tls.key.c_str(),
                                                   options_.tls.mutual() ? options_.tls.client_ca.c_str() : nullptr);
  else
    server_ = std::make_unique<httplib::Server>();
  const int threads = options_.max_clients;
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  server_->set_payload_max_length(kMaxHttpBodyBytes);
  server_->set_read_timeout(kHttpIoTimeout);
  server_->set_write_timeout(kHttpIoTimeout);
  server_->set_keep_alive_max_count(kHttpKeepAliveMaxRequests);
  // httplib writes a response's headers and body in separate sends: with Nagle's algorithm the
  // body waits for the client's delayed ACK of the headers, 40 ms a request on a kept-alive
  // connection (the browser's 23 module requests took 0.4 s instead of 0.05 s).
  server_->set_tcp_nodelay(true);
  httplib::Headers security;
  for (const auto& [name, value] : securityHeaders()) security.emplace(name, value);
  server_->set_default_headers(security);
  server_->set_pre_routing_handler([](const httplib::Request& req, httplib::Response&) {
    startRequestClock(req);
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // httplib's own refusals (a body over the limit, a malformed request) get the error JSON too.
  server_->set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
    // Answered already (a route's own error: its body is a content provider, see http_body.hpp).
    if (!res.body.empty() || res.has_header("Content-Type")) return httplib::Server::HandlerResponse::Unhandled;
    sendError(res, HttpError(res.status, codeOfHttpStatus(res.status),
                             res.status == 413 ? "the request body is over " + std::to_string(kMaxHttpBodyBytes) + " bytes"
                                               : std::string("the request was refused (HTTP ") + std::to_string(res.status) + ")"));
    return httplib::Server::HandlerResponse::Handled;
  }));
  server_->set_logger(logRequest);
  const auto all = [this](const httplib::Request& req, httplib::Response& res) { dispatch(req, res); };
  server_->Get(".*", all);
  server_->Post(".*", all);
  server_->Put(".*", all);
  server_->Patch(".*", all);
  server_->Delete(".*", all);
  server_->Options(".*", all);
  addRoutes();
  addJobRoutes();
  addStudyRoutes();
}

HttpGateway::~HttpGateway() { stop(); }

int HttpGateway::bind() {
  if (!server_->is_valid())
    throw std::runtime_error("cannot serve HTTPS with --tls-cert " + options_.tls.cert + " and --tls-key " + options_.tls.key);
  int port = options_.port;
  if (port == 0) {
    port = server_->bind_to_any_port(options_.host);
    if (port < 0) port = 0;
  } else if (!server_->bind_to_port(options_.host, port)) {
    port = 0;
  }
  if (port <= 0)
    throw std::runtime_error("cannot listen on " + options_.host + ":" + std::to_string(options_.port) + " (--http)");
  guard_.port = port;
  return port;
}

void HttpGateway::start() {
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

void HttpGateway::stop() {
  shutting_down_ = true;
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

void HttpGateway::dispatch(const httplib::Request& req, httplib::Response& res) {
  try {
    const GuardedRequest guarded{req.method, requestHeader(req, "Host"), requestHeader(req, "Origin"), requestHeader(req, "Content-Type")};
    if (auto refused = guardRequest(guard_, guarded)) throw *refused;
    if (req.path != "/api" && req.path.rfind("/api/", 0) != 0) {
      if (req.method != "GET" && req.method != "HEAD") {
        res.set_header("Allow", "GET, HEAD");
        throw HttpError(405, "METHOD_NOT_ALLOWED", req.method + " is not allowed on " + req.path + " (GET, HEAD)");
      }
      serveStatic(req, res);
      return;
    }
    const Router::Found found = router_->find(req.method, req.path);
    if (found.handler) {
      (*found.handler)(req, res, found.groups);
      return;
    }
    if (found.allowed.empty()) throw HttpError(404, "NOT_FOUND", "no API route " + req.path);
    std::string allow;
    for (const auto& m : found.allowed) allow += (allow.empty() ? "" : ", ") + m;
    res.set_header("Allow", allow);
    throw HttpError(405, "METHOD_NOT_ALLOWED", req.method + " is not allowed on " + req.path + " (" + allow + ")");
  } catch (const HttpError& e) {
    sendError(res, e);
  } catch (const std::exception& e) {
    sendError(res, HttpError(500, "INTERNAL", std::string("internal error: ") + e.what()));
  }
}

void HttpGateway::serveStatic(const httplib::Request& req, httplib::Response& res) {
  std::error_code ec;
  if (!std::filesystem::is_directory(options_.dashboard_dir, ec)) {
    res.status = 503;
    res.set_content("The dashboard's files are missing: no directory " + options_.dashboard_dir +
                        (options_.dashboard_dir_given ? std::string(" (--dashboard-dir)")
                                                      : " (looked for " + defaultDashboardPlaces() + "; --dashboard-dir DIR names another)") +
                        ". The JSON API under /api/ works.\n",
                    "text/plain; charset=utf-8");
    return;
  }
  const auto file = staticFile(options_.dashboard_dir, req.path);
  if (!file) {
    res.status = 404;
    res.set_content("not found: " + req.path + "\n", "text/plain; charset=utf-8");
    return;
  }
  StaticContent content;
  try {
    content = staticContent(*file);
  } catch (const std::runtime_error& e) {
    throw HttpError(500, "INTERNAL", e.what());
  }
  res.set_header("Cache-Control", "no-cache");  // not content-hashed: revalidated every time (ETag)
  res.set_header("ETag", content.etag);
  if (requestHeader(req, "If-None-Match") == content.etag) {
    res.status = 304;
    return;
  }
  setBody(res, content.body, acceptsGzip(req));
}

void HttpGateway::addRoutes() {
  router_->add("GET", "/api/health", [this](const httplib::Request&, httplib::Response& res, const std::smatch&) {
    if (!shutting_down_) return sendJson(res, 200, R"({"status":"SERVING"})");
    const HttpError e(503, "UNAVAILABLE", "the server is shutting down");
    nlohmann::json body = nlohmann::json::parse(errorJson(e));
    body["status"] = "NOT_SERVING";
    sendJson(res, 503, body.dump());
  });
  router_->add("GET", "/api/model-info", [this](const httplib::Request& req, httplib::Response& res, const std::smatch&) {
    v1::GetModelInfoResponse info;
    rpc_.call("GetModelInfo", req.get_header_value("Authorization"), v1::GetModelInfoRequest(), &info);
    sendJson(res, 200, messageJson(info));
  });
  router_->add("POST", "/api/rpc/([A-Za-z0-9_]+)", [this](const httplib::Request& req, httplib::Response& res,
                                                        const std::smatch& m) {
    const auto* method = serviceMethod(m[1].str());
    if (!method) throw HttpError(404, "NOT_FOUND", "wheelset.v1.WheelsetService has no method " + m[1].str());
    if (method->server_streaming() || method->client_streaming())
      throw HttpError(400, "INVALID_ARGUMENT",
                      method->name() + " streams: use " +
                          (method->name() == "WatchJob" ? "GET /api/jobs/{id}/events" : "GET /api/jobs/{id}/result"));
    auto* factory = google::protobuf::MessageFactory::generated_factory();
    std::unique_ptr<google::protobuf::Message> request(factory->GetPrototype(method->input_type())->New());
    std::unique_ptr<google::protobuf::Message> response(factory->GetPrototype(method->output_type())->New());
    parseJsonMessage(req.body, request.get());
    rpc_.call(*method, req.get_header_value("Authorization"), *request, response.get());
    sendJson(res, method->output_type() == v1::StartJobResponse::descriptor() ? 201 : 200, messageJson(*response));
  });
}

}  // namespace wheelset::server
