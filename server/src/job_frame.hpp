#pragma once
// The job workers' wire format (server <-> wheelset-job-worker / wheelset-optimise-worker, over
// the worker's stdin and stdout): a frame is 1 kind byte, a 4-byte little-endian payload length,
// and the payload. The server writes a request frame and the cache frames, then closes the
// worker's stdin; the worker writes event frames while it runs and ends with one result or one
// failure frame. Payloads are serialised protobuf (JobRequest, JobEvent, JobResult, CaseResult)
// or, for a failure, 1 class byte followed by the message.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wheelset::server {

enum class FrameKind : std::uint8_t {
  kRequest = 'Q',        // server -> worker: the JobRequest
  kCacheEntry = 'C',     // server -> worker: a CaseResult (case_json, values) already in the store
  kEvent = 'E',          // worker -> server: a JobEvent
  kResult = 'R',         // worker -> server: the JobResult of work that ran to its end
  kPartialResult = 'P',  // worker -> server: the JobResult of work stopped at one of its checks
  kFailure = 'F',        // worker -> server: FailureClass byte + message
};

enum class FailureClass : std::uint8_t {
  kValidation = 'V',   // ValidationError
  kNumerical = 'N',    // NumericalError, ConvergenceError
  kCancelled = 'C',    // CancelledError: stopped inside the models, nothing to return
  kOutOfMemory = 'M',  // std::bad_alloc under the worker's memory limit
  kInternal = 'I',     // anything else
};

/// A frame's payload is at most this: a job's result is bounded by --max-job-result-mb (512 by
/// default) and by SQLite's 1e9-byte value; 1 GiB leaves room for both.
inline constexpr std::uint32_t kMaxFramePayload = 1u << 30;
inline constexpr std::size_t kFrameHeaderBytes = 5;

struct Frame {
  FrameKind kind;
  std::string payload;
};

struct Failure {
  FailureClass cls;
  std::string message;
};

/// A malformed stream: an unknown kind, a length over kMaxFramePayload, a stream ending inside a
/// frame, a failure payload without its class.
class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string encodeFrame(FrameKind kind, std::string_view payload);
std::string encodeFailure(FailureClass cls, std::string_view message);
Failure decodeFailure(std::string_view payload);

/// Frames from a byte stream that arrives in pieces (a pipe read as it fills).
class FrameDecoder {
 public:
  void append(std::string_view bytes) { buffer_.append(bytes); }
  /// The next whole frame, nullopt until one has arrived; FrameError for a malformed header.
  std::optional<Frame> next();
  /// At the end of the stream: FrameError when it ended inside a frame.
  void finish() const;

 private:
  std::string buffer_;
  std::size_t offset_ = 0;
};

/// Writes a whole frame to a blocking descriptor (EINTR retried); false when the reader has gone
/// (EPIPE) or another write error.
bool writeFrame(int fd, FrameKind kind, std::string_view payload);
/// Reads a whole frame from a blocking descriptor; nullopt at the end of the stream between
/// frames, FrameError inside one.
std::optional<Frame> readFrame(int fd);

}  // namespace wheelset::server
