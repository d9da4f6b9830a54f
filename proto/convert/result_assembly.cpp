#include "result_assembly.hpp"

#include <stdexcept>

namespace wheelset::proto {

void ResultAssembler::add(const v1::JobResultChunk& c) {
  const auto at = [&] {
    return " (chunk at offset " + std::to_string(c.offset()) + " of " + std::to_string(c.data().size()) +
           " bytes, total " + std::to_string(c.total_bytes()) + "; " + std::to_string(bytes_.size()) + " bytes so far)";
  };
  if (last_) throw std::runtime_error("job result: a chunk after the last one" + at());
  if (total_ < 0) {
    if (c.total_bytes() < 0) throw std::runtime_error("job result: a negative total" + at());
    total_ = c.total_bytes();
    bytes_.reserve(static_cast<std::size_t>(total_));
  }
  if (c.total_bytes() != total_) throw std::runtime_error("job result: the total changed from " + std::to_string(total_) + at());
  if (c.offset() != received()) throw std::runtime_error("job result: a chunk out of order" + at());
  if (received() + static_cast<std::int64_t>(c.data().size()) > total_)
    throw std::runtime_error("job result: more bytes than the total" + at());
  bytes_ += c.data();
  last_ = c.last();
  if (last_ && received() != total_) throw std::runtime_error("job result: the last chunk ends short of the total" + at());
}

v1::JobResult ResultAssembler::result() const {
  if (!complete())
    throw std::runtime_error("job result: incomplete (" + std::to_string(bytes_.size()) + " of " +
                             std::to_string(total_) + " bytes)");
  v1::JobResult r;
  if (!r.ParseFromString(bytes_)) throw std::runtime_error("job result: " + std::to_string(total_) + " bytes that do not parse");
  return r;
}

}  // namespace wheelset::proto
