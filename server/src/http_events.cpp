#include "http_events.hpp"

#include "http_rpc.hpp"
#include "http_status.hpp"

namespace wheelset::server {

namespace {

std::int64_t sequenceValue(const std::string& text, const char* what) {
  std::size_t used = 0;
  long long v = -1;
  try {
    // Digits only (std::stoll would take a sign and leading blanks).
    if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) v = std::stoll(text, &used);
  } catch (...) {
    used = 0;  // out of range
  }
  if (used == 0 || used != text.size() || v < 0)
    throw HttpError(400, "INVALID_ARGUMENT", std::string(what) + " is an event sequence >= 0, got '" + text + "'", what);
  return v;
}

}  // namespace

std::string sseFrame(std::optional<std::int64_t> id, std::string_view event, std::string_view data) {
  std::string out;
  if (id) out += std::string("id: ") + std::to_string(*id) + "\n";
  out += std::string("event: ") + std::string(event) + "\n";
  std::size_t start = 0;
  for (;;) {  // a line break inside the data continues it on another data line
    const auto end = data.find('\n', start);
    out += std::string("data: ") + std::string(data.substr(start, end == std::string_view::npos ? end : end - start)) + "\n";
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out + "\n";
}

std::string sseHeartbeat() { return ": keep-alive\n\n"; }

std::int64_t resumeSequence(const std::optional<std::string>& last_event_id, const std::optional<std::string>& after) {
  if (last_event_id) return sequenceValue(*last_event_id, "Last-Event-ID");
  if (after) return sequenceValue(*after, "after");
  return 0;
}

JobEventStream::JobEventStream(v1::WheelsetService::Stub& stub, const std::string& authorization,
                               const std::string& job_id, std::int64_t after_sequence)
    : after_sequence_(after_sequence) {
  try {
    prepareContext(ctx_, authorization);
  } catch (...) {
    cq_.Shutdown();
    pending_ = Pending::kDone;
    throw;
  }
  v1::WatchJobRequest request;
  request.set_job_id(job_id);
  request.set_after_sequence(after_sequence);
  reader_ = stub.PrepareAsyncWatchJob(&ctx_, request, &cq_);
  reader_->StartCall(this);
  pending_ = Pending::kStart;
}

JobEventStream::~JobEventStream() {
  if (pending_ != Pending::kDone) {
    ctx_.TryCancel();
    v1::JobEvent discarded;
    bool got = false;
    while (pending_ != Pending::kDone) step(std::chrono::system_clock::time_point::max(), &discarded, &got);
  }
  cq_.Shutdown();
  void* tag = nullptr;
  bool ok = false;
  while (cq_.Next(&tag, &ok)) {}
}

bool JobEventStream::step(std::chrono::system_clock::time_point deadline, v1::JobEvent* event, bool* got_event) {
  if (pending_ == Pending::kNone) {
    reader_->Read(&incoming_, this);
    pending_ = Pending::kRead;
  }
  void* tag = nullptr;
  bool ok = false;
  switch (cq_.AsyncNext(&tag, &ok, deadline)) {
    case grpc::CompletionQueue::TIMEOUT: return false;
    case grpc::CompletionQueue::SHUTDOWN:
      status_ = grpc::Status(grpc::StatusCode::INTERNAL, "the event stream's queue shut down");
      pending_ = Pending::kDone;
      return true;
    case grpc::CompletionQueue::GOT_EVENT: break;
  }
  const auto finish = [&] {
    reader_->Finish(&status_, this);
    pending_ = Pending::kFinish;
  };
  switch (pending_) {
    case Pending::kStart:
      if (ok) pending_ = Pending::kNone;
      else finish();
      break;
    case Pending::kRead:
      if (ok) {
        *event = std::move(incoming_);
        *got_event = true;
        pending_ = Pending::kNone;
      } else {
        finish();  // the stream ended: its status next
      }
      break;
    case Pending::kFinish:
      pending_ = Pending::kDone;
      noteCallerOf(ctx_);
      break;
    case Pending::kNone:
    case Pending::kDone: break;
  }
  return true;
}

JobEventStream::Next JobEventStream::next(std::chrono::system_clock::time_point deadline, v1::JobEvent* event) {
  while (pending_ != Pending::kDone) {
    bool got = false;
    if (!step(deadline, event, &got)) return Next::kTimeout;
    // WatchJob sends a finished job's final event again to a watcher already past it (its
    // documented resume: the final state is always told); a reconnect must see no event twice.
    if (got && event->sequence() > after_sequence_) return Next::kEvent;
  }
  return Next::kEnd;
}

std::string JobEventStream::invalidField() const { return invalidFieldOf(ctx_); }

}  // namespace wheelset::server
