#include "result_chunks.hpp"

#include <algorithm>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

int chunkBytes(std::int64_t requested) {
  if (requested == 0) return kDefaultChunkBytes;
  if (requested < kMinChunkBytes || requested > kMaxChunkBytes)
    throw ValidationError("max_chunk_bytes", std::to_string(requested),
                          "0 (default " + std::to_string(kDefaultChunkBytes) + ") or " + std::to_string(kMinChunkBytes) +
                              " <= max_chunk_bytes <= " + std::to_string(kMaxChunkBytes));
  return static_cast<int>(requested);
}

bool streamChunks(std::int64_t total, int chunk, const std::function<std::string(std::int64_t, int)>& read,
                  const std::function<bool(const v1::JobResultChunk&)>& write) {
  std::int64_t offset = 0;
  do {
    const int n = static_cast<int>(std::min<std::int64_t>(chunk, total - offset));
    v1::JobResultChunk c;
    c.set_offset(offset);
    c.set_total_bytes(total);
    c.set_data(n > 0 ? read(offset, n) : std::string());
    offset += n;
    c.set_last(offset >= total);
    if (!write(c)) return false;
  } while (offset < total);
  return true;
}

}  // namespace wheelset::server
