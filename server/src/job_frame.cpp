#include "job_frame.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace wheelset::server {

namespace {

bool knownKind(std::uint8_t k) {
  switch (static_cast<FrameKind>(k)) {
    case FrameKind::kRequest:
    case FrameKind::kCacheEntry:
    case FrameKind::kEvent:
    case FrameKind::kResult:
    case FrameKind::kPartialResult:
    case FrameKind::kFailure: return true;
  }
  return false;
}

bool knownClass(std::uint8_t c) {
  switch (static_cast<FailureClass>(c)) {
    case FailureClass::kValidation:
    case FailureClass::kNumerical:
    case FailureClass::kCancelled:
    case FailureClass::kOutOfMemory:
    case FailureClass::kInternal: return true;
  }
  return false;
}

// The header's length, checked with its kind.
std::uint32_t payloadLength(std::string_view header) {
  const auto kind = static_cast<std::uint8_t>(header[0]);
  if (!knownKind(kind)) throw FrameError("a worker frame of unknown kind " + std::to_string(kind));
  std::uint32_t n = 0;
  for (int i = 4; i >= 1; --i) n = (n << 8) | static_cast<std::uint8_t>(header[static_cast<std::size_t>(i)]);
  if (n > kMaxFramePayload) throw FrameError("a worker frame of " + std::to_string(n) + " bytes (at most " +
                                             std::to_string(kMaxFramePayload) + ")");
  return n;
}

// Reads exactly n bytes unless the stream ends first; returns how many were read.
std::size_t readFully(int fd, char* out, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::read(fd, out + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw FrameError("reading a worker frame: " + std::string(strerror(errno)));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

}  // namespace

std::string encodeFrame(FrameKind kind, std::string_view payload) {
  if (payload.size() > kMaxFramePayload)
    throw FrameError("a worker frame of " + std::to_string(payload.size()) + " bytes (at most " +
                     std::to_string(kMaxFramePayload) + ")");
  const auto n = static_cast<std::uint32_t>(payload.size());
  std::string f;
  f.reserve(kFrameHeaderBytes + payload.size());
  f.push_back(static_cast<char>(kind));
  for (int i = 0; i < 4; ++i) f.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  f.append(payload);
  return f;
}

std::string encodeFailure(FailureClass cls, std::string_view message) {
  std::string p(1, static_cast<char>(cls));
  p.append(message);
  return p;
}

Failure decodeFailure(std::string_view payload) {
  if (payload.empty() || !knownClass(static_cast<std::uint8_t>(payload[0])))
    throw FrameError("a worker failure frame without its class");
  return {static_cast<FailureClass>(payload[0]), std::string(payload.substr(1))};
}

std::optional<Frame> FrameDecoder::next() {
  const std::string_view rest = std::string_view(buffer_).substr(offset_);
  if (rest.size() < kFrameHeaderBytes) return std::nullopt;
  const std::uint32_t n = payloadLength(rest);
  if (rest.size() < kFrameHeaderBytes + n) return std::nullopt;
  Frame f{static_cast<FrameKind>(rest[0]), std::string(rest.substr(kFrameHeaderBytes, n))};
  offset_ += kFrameHeaderBytes + n;
  if (offset_ == buffer_.size()) {  // drop what was consumed, so a long stream does not grow
    buffer_.clear();
    offset_ = 0;
  }
  return f;
}

void FrameDecoder::finish() const {
  if (offset_ != buffer_.size())
    throw FrameError("the worker's output ended inside a frame (" + std::to_string(buffer_.size() - offset_) +
                     " bytes of it)");
}

bool writeFrame(int fd, FrameKind kind, std::string_view payload) {
  const std::string f = encodeFrame(kind, payload);
  std::size_t done = 0;
  while (done < f.size()) {
    const ssize_t w = ::write(fd, f.data() + done, f.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

std::optional<Frame> readFrame(int fd) {
  char header[kFrameHeaderBytes];
  const std::size_t got = readFully(fd, header, kFrameHeaderBytes);
  if (got == 0) return std::nullopt;
  if (got < kFrameHeaderBytes) throw FrameError("the stream ended inside a frame's header");
  const std::uint32_t n = payloadLength(std::string_view(header, kFrameHeaderBytes));
  Frame f{static_cast<FrameKind>(header[0]), std::string(n, '\0')};
  if (readFully(fd, f.payload.data(), n) < n) throw FrameError("the stream ended inside a frame");
  return f;
}

}  // namespace wheelset::server
