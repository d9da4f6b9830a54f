// The gateway's job routes (http_gateway.hpp lists them): list, start, get, cancel, rerun,
// delete, the events stream and the result.
#include <httplib.h>

#include <algorithm>

#include "enum_word.hpp"
#include "http_events.hpp"
#include "http_gateway.hpp"
#include "http_job_result.hpp"
#include "http_request.hpp"
#include "http_router.hpp"

namespace wheelset::server {

namespace {

constexpr const char* kJobId = "/api/jobs/([A-Za-z0-9._-]+)";
// How often a waiting event stream wakes to see whether the gateway is stopping.
constexpr auto kSseStopPoll = std::chrono::seconds(1);

std::string route(const char* tail) { return std::string(kJobId) + tail; }

std::string authorizationOf(const httplib::Request& req) { return req.get_header_value("Authorization"); }

void answer(httplib::Response& res, int status, const google::protobuf::Message& m) { sendJson(res, status, messageJson(m)); }

// An enum of ListJobs by its short name or its own ("running" or "JOB_STATE_RUNNING", any case);
// "" for every value (UNSPECIFIED).
template <class Enum, class Parse>
Enum enumParam(const std::string& text, const std::string& prefix, Parse parse, const char* field, const char* names) {
  if (text.empty()) return Enum{};
  if (const auto value = proto::parseEnumWord<Enum>(text, prefix, parse)) return *value;
  std::string rule = std::string(field) + " is " + names + " (or " + prefix + "...), got '";
  rule.append(text).append("'");
  throw HttpError(400, "INVALID_ARGUMENT", rule, field);
}

v1::JobState stateParam(const std::string& text) {
  return enumParam<v1::JobState>(text, "JOB_STATE_", v1::JobState_Parse, "state",
                                 "queued, running, succeeded, failed, cancelled or interrupted");
}

v1::JobKind kindParam(const std::string& text) {
  return enumParam<v1::JobKind>(text, "JOB_KIND_", v1::JobKind_Parse, "kind", "study, optimisation, forced or analysis");
}

bool boolParam(const std::string& text, const char* name) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0" || text.empty()) return false;
  throw HttpError(400, "INVALID_ARGUMENT", std::string(name) + " is true or false, got '" + text + "'", name);
}

template <class Request>
Request jobIdRequest(const std::smatch& m) {
  Request r;
  r.set_job_id(m[1].str());
  return r;
}

}  // namespace

void HttpGateway::addJobRoutes() {
  router_->add("GET", "/api/jobs", [this](const httplib::Request& req, httplib::Response& res, const std::smatch&) {
    v1::ListJobsRequest request;
    if (auto s = requestParam(req, "state")) request.set_state(stateParam(*s));
    request.set_page_size(requestInt(req, "page_size", 0, INT_MIN, INT_MAX));  // the service checks its range
    if (auto s = requestParam(req, "page_token")) request.set_page_token(*s);
    if (auto s = requestParam(req, "with_payload")) request.set_with_payload(boolParam(*s, "with_payload"));
    if (auto s = requestParam(req, "kind")) request.set_kind(kindParam(*s));
    if (auto s = requestParam(req, "owner")) request.set_owner(*s);  // the service checks its length
    v1::ListJobsResponse response;
    rpc_.call("ListJobs", authorizationOf(req), request, &response);
    answer(res, 200, response);
  });
  router_->add("POST", "/api/jobs", [this](const httplib::Request& req, httplib::Response& res, const std::smatch&) {
    v1::JobRequest request;
    parseJsonMessage(req.body, &request);
    v1::StartJobResponse response;
    switch (request.kind_case()) {
      case v1::JobRequest::kStudy: rpc_.call("StartStudy", authorizationOf(req), request.study(), &response); break;
      case v1::JobRequest::kOptimisation:
        rpc_.call("StartOptimisation", authorizationOf(req), request.optimisation(), &response);
        break;
      case v1::JobRequest::kForced: rpc_.call("StartForced", authorizationOf(req), request.forced(), &response); break;
      case v1::JobRequest::kAnalysis: rpc_.call("StartAnalysis", authorizationOf(req), request.analysis(), &response); break;
      case v1::JobRequest::KIND_NOT_SET:
        throw HttpError(400, "INVALID_ARGUMENT", "a JobRequest has one of study, optimisation, forced or analysis", "kind");
    }
    answer(res, 201, response);
  });
  router_->add("GET", kJobId, [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
    v1::GetJobResponse response;
    rpc_.call("GetJob", authorizationOf(req), jobIdRequest<v1::GetJobRequest>(m), &response);
    answer(res, 200, response);
  });
  router_->add("DELETE", kJobId, [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
    v1::DeleteJobResponse response;
    rpc_.call("DeleteJob", authorizationOf(req), jobIdRequest<v1::DeleteJobRequest>(m), &response);
    answer(res, 200, response);
  });
  router_->add("POST", route("/cancel"), [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
    v1::CancelJobResponse response;
    rpc_.call("CancelJob", authorizationOf(req), jobIdRequest<v1::CancelJobRequest>(m), &response);
    answer(res, 200, response);
  });
  router_->add("POST", route("/rerun"), [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
    v1::StartJobResponse response;
    rpc_.call("RerunJob", authorizationOf(req), jobIdRequest<v1::RerunJobRequest>(m), &response);
    answer(res, 201, response);
  });
  router_->add("GET", route("/result"), [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
    const v1::Job job = fetchJob(rpc_, authorizationOf(req), m[1].str());
    answer(res, 200,
           fetchJobResult(rpc_, authorizationOf(req), job, kMaxResultJsonBytes,
                          "page a study's rows with /api/jobs/" + job.job_id() + "/table or take /api/jobs/" + job.job_id() +
                              "/study.csv"));
  });
  router_->add("GET", route("/events"), [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
    serveEvents(req, res, m[1].str());
  });
}

namespace {

// One event stream's state between httplib's calls of its content provider; counted among the
// gateway's open streams while it lives.
struct EventStreamState {
  explicit EventStreamState(std::atomic<int>& open) : open_streams(open) {}
  ~EventStreamState() { --open_streams; }
  EventStreamState(const EventStreamState&) = delete;
  EventStreamState& operator=(const EventStreamState&) = delete;
  std::atomic<int>& open_streams;
  std::unique_ptr<JobEventStream> stream;
  std::optional<v1::JobEvent> pending;  // read before the headers went out
  bool ended = false;                   // the stream ended before the headers went out
  std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
};

}  // namespace

void HttpGateway::serveEvents(const httplib::Request& req, httplib::Response& res, const std::string& job_id) {
  const std::int64_t after = resumeSequence(requestHeader(req, "Last-Event-ID"), requestParam(req, "after"));
  const int most = std::max(1, static_cast<int>(options_.max_clients * kEventStreamShareOfClients));
  if (++event_streams_ > most) {
    --event_streams_;
    throw HttpError(429, "RESOURCE_EXHAUSTED",
                    "too many event streams open at once (" + std::to_string(most) + " of --max-http-clients " +
                        std::to_string(options_.max_clients) + "); retry later or poll GET /api/jobs/" + job_id);
  }
  auto state = std::make_shared<EventStreamState>(event_streams_);
  state->stream = std::make_unique<JobEventStream>(rpc_.stub(), authorizationOf(req), job_id, after);
  v1::JobEvent first;
  switch (state->stream->next(std::chrono::system_clock::now() + kSseFirstAnswerWait, &first)) {
    case JobEventStream::Next::kEvent: state->pending = std::move(first); break;
    case JobEventStream::Next::kEnd:
      if (!state->stream->status().ok()) throw errorOfStatus(state->stream->status(), state->stream->invalidField());
      state->ended = true;
      break;
    case JobEventStream::Next::kTimeout: break;
  }
  res.status = 200;
  res.set_header("Cache-Control", "no-store");
  res.set_header("X-Accel-Buffering", "no");  // a reverse proxy in front must not buffer the stream
  res.set_chunked_content_provider("text/event-stream", [this, state](std::size_t, httplib::DataSink& sink) {
    const auto write = [&](const std::string& text) {
      if (!sink.write(text.data(), text.size())) {
        state->stream->cancel();  // the browser left: the WatchJob call ends
        return false;
      }
      noteStreamedBytes(static_cast<std::int64_t>(text.size()));
      state->last_write = std::chrono::steady_clock::now();
      return true;
    };
    const auto end = [&](const std::string& frame) {
      if (write(frame)) sink.done();
      return true;
    };
    if (state->pending) {
      const v1::JobEvent e = std::move(*state->pending);
      state->pending.reset();
      return write(sseFrame(e.sequence(), "job", messageJson(e)));
    }
    for (;;) {
      if (state->ended || shutting_down_) {
        const grpc::Status& s = state->stream->status();
        if (!state->ended || !s.ok()) {
          const HttpError e = state->ended ? errorOfStatus(s, state->stream->invalidField())
                                           : HttpError(503, "UNAVAILABLE", "the server is shutting down; reconnect");
          return end(sseFrame(std::nullopt, "error", errorJson(e)));
        }
        return end(sseFrame(std::nullopt, "end", "{}"));
      }
      const auto heartbeat_due = state->last_write + kSseHeartbeat;
      const auto wake = std::min(heartbeat_due, std::chrono::steady_clock::now() + kSseStopPoll);
      const auto wait = wake - std::chrono::steady_clock::now();
      v1::JobEvent e;
      switch (state->stream->next(std::chrono::system_clock::now() +
                                      std::chrono::duration_cast<std::chrono::system_clock::duration>(wait),
                                  &e)) {
        case JobEventStream::Next::kEvent: return write(sseFrame(e.sequence(), "job", messageJson(e)));
        case JobEventStream::Next::kEnd: state->ended = true; continue;
        case JobEventStream::Next::kTimeout:
          if (std::chrono::steady_clock::now() >= heartbeat_due) return write(sseHeartbeat());
          continue;
      }
    }
  });
}

}  // namespace wheelset::server
