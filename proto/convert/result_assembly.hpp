#pragma once
// A job's result put back together from GetJobResult's chunks (the clients' side of
// server/src/result_chunks.hpp). Every chunk must continue the previous one: a gap, an overlap,
// a changed total or data beyond it is an error, never a silently corrupt result.

#include <cstdint>
#include <string>

#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::proto {

class ResultAssembler {
 public:
  /// Appends the next chunk; std::runtime_error (naming offset and total) when it does not
  /// continue the bytes so far or comes after the last one.
  void add(const v1::JobResultChunk& chunk);
  /// The last chunk has come and the bytes add up to its total.
  bool complete() const { return last_ && static_cast<std::int64_t>(bytes_.size()) == total_; }
  std::int64_t received() const { return static_cast<std::int64_t>(bytes_.size()); }
  /// The parsed result; std::runtime_error when incomplete or unreadable.
  v1::JobResult result() const;

 private:
  std::string bytes_;
  std::int64_t total_ = -1;
  bool last_ = false;
};

}  // namespace wheelset::proto
