#pragma once
// A job's events as Server-Sent Events (GET /api/jobs/{id}/events, http_gateway.hpp), from the
// service's WatchJob on the in-process channel:
//   id: <sequence>\nevent: job\ndata: <JobEvent JSON>\n\n     per event,
//   event: end\ndata: {}\n\n                                  after the event of a final state,
//   event: error\ndata: {"error":{...}}\n\n                    when the stream fails after its start,
//   : keep-alive\n\n                                         every kSseHeartbeat without an event.
// The stream is read through a completion queue with a deadline, so that the HTTP side can send
// heartbeats and notice a browser that left (a failed write cancels the call's ClientContext).

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "wheelset/v1/wheelset.grpc.pb.h"

namespace wheelset::server {

/// A comment line this often keeps proxies and browsers from closing an idle stream, and finds
/// a browser that left (the write fails) within two periods.
inline constexpr std::chrono::seconds kSseHeartbeat{15};
/// How long the route waits for WatchJob's first answer before it sends the response's headers:
/// the service refuses (NOT_FOUND, PERMISSION_DENIED, RESOURCE_EXHAUSTED) at once, so a refusal
/// is a JSON error with its HTTP code; a job without new events yet starts the stream after it.
inline constexpr std::chrono::milliseconds kSseFirstAnswerWait{1000};

/// One SSE frame: an `id:` line when `id` is set, the `event:` line, one `data:` line per line
/// of `data`, and the blank line.
std::string sseFrame(std::optional<std::int64_t> id, std::string_view event, std::string_view data);
/// The heartbeat comment.
std::string sseHeartbeat();
/// The sequence to resume after: the Last-Event-ID header when present (a reconnect), else the
/// `after` query value, else 0; HttpError 400 for a value that is no integer >= 0.
std::int64_t resumeSequence(const std::optional<std::string>& last_event_id, const std::optional<std::string>& after);

/// A WatchJob call read with deadlines. Not thread-safe: one reader.
class JobEventStream {
 public:
  enum class Next { kEvent, kEnd, kTimeout };

  JobEventStream(v1::WheelsetService::Stub& stub, const std::string& authorization, const std::string& job_id,
                 std::int64_t after_sequence);
  /// Cancels the call when it has not ended, and waits for gRPC to release it.
  ~JobEventStream();
  JobEventStream(const JobEventStream&) = delete;
  JobEventStream& operator=(const JobEventStream&) = delete;

  /// The next event (kEvent, into `event`), the stream's end (kEnd: status()), or nothing before
  /// `deadline` (kTimeout; call again).
  Next next(std::chrono::system_clock::time_point deadline, v1::JobEvent* event);
  /// The final status, once next() returned kEnd.
  const grpc::Status& status() const { return status_; }
  /// The field a refused call names (trailing metadata), once ended.
  std::string invalidField() const;
  /// Stops the call (the browser left).
  void cancel() { ctx_.TryCancel(); }

 private:
  enum class Pending { kNone, kStart, kRead, kFinish, kDone };
  bool step(std::chrono::system_clock::time_point deadline, v1::JobEvent* event, bool* got_event);

  grpc::ClientContext ctx_;
  grpc::CompletionQueue cq_;
  std::unique_ptr<grpc::ClientAsyncReader<v1::JobEvent>> reader_;
  v1::JobEvent incoming_;
  grpc::Status status_;
  Pending pending_ = Pending::kNone;
  std::int64_t after_sequence_ = 0;  // events at or before it are not passed on
};

}  // namespace wheelset::server
