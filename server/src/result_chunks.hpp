#pragma once
// A job's result on the wire. Results are as large as the work asked for (a 3000 s time-domain
// run serialises to 144 MB; SQLite keeps blobs up to 1e9 bytes), but a gRPC message is limited
// to 16 MiB: GetJob carries a result inline only when it is small, and GetJobResult streams any
// result in chunks well below the limit.

#include <cstdint>
#include <functional>
#include <string>

#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

// The gRPC message limit of the server and of its own clients (server main, CLI, Python client).
inline constexpr std::int64_t kMessageLimitBytes = 16 << 20;
// The receive limit of any other gRPC client left at its default: every reply stays below it.
inline constexpr std::int64_t kDefaultClientReceiveBytes = 4 << 20;
// GetJob's inline result, at most: half a default client's limit, leaving room for the request.
inline constexpr std::int64_t kMaxInlineResultBytes = kDefaultClientReceiveBytes / 2;
// ListJobs with_payload: the requests and inline results of one page, at most (the summaries
// take the rest of a default client's limit).
inline constexpr std::int64_t kMaxPagePayloadBytes = 3 << 20;
// GetJobResult's chunk when the request asks for none (max_chunk_bytes = 0).
inline constexpr int kDefaultChunkBytes = 1 << 20;
// The smallest chunk allowed: the largest result (1e9 bytes) in fewer than 16 000 messages.
inline constexpr int kMinChunkBytes = 64 << 10;
// The largest chunk: half a default client's limit, so that a chunk and its framing reach any
// client (a 4 MiB chunk is refused by one with the default limit).
inline constexpr int kMaxChunkBytes = static_cast<int>(kDefaultClientReceiveBytes / 2);

/// The chunk size for a request's max_chunk_bytes: the default for 0, else the value when it is
/// in [kMinChunkBytes, kMaxChunkBytes]; ValidationError naming max_chunk_bytes otherwise.
int chunkBytes(std::int64_t requested);

/// Streams `total` bytes, read by `read(offset, n)`, as chunks of at most `chunk` bytes to
/// `write`, in order, the last with `last` set; an empty result is one empty chunk. Returns false
/// when `write` returned false (the client went away).
bool streamChunks(std::int64_t total, int chunk, const std::function<std::string(std::int64_t, int)>& read,
                  const std::function<bool(const v1::JobResultChunk&)>& write);

}  // namespace wheelset::server
