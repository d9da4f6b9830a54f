#pragma once
// Reads one job's stored result (a BLOB of up to 1e9 bytes) piece by piece for GetJobResult,
// without loading it whole. It has its own read-only connection to the store, so a stream never
// holds the store's mutex between chunks, and one incremental-blob handle for the whole stream,
// whose overflow-page cache makes reading the pieces in order linear in the size (a fresh
// handle per piece would walk the page chain from the start each time).
//
// The stream reads one snapshot (SQLite's read transaction), which keeps a WAL checkpoint from
// resetting the log past it until the stream ends; results are written once, so the snapshot
// is the result as finished.

#include <cstdint>
#include <string>

struct sqlite3;
struct sqlite3_blob;

namespace wheelset::server {

class ResultReader {
 public:
  /// Opens the result of the job stored at `rowid` of the jobs table in `store_path`.
  /// RpcError NOT_FOUND when the job has gone (deleted since it was looked up).
  ResultReader(const std::string& store_path, std::int64_t rowid, const std::string& job_id);
  ~ResultReader();
  ResultReader(const ResultReader&) = delete;
  ResultReader& operator=(const ResultReader&) = delete;

  std::int64_t size() const { return size_; }
  /// `n` bytes from `offset` (offset + n <= size()).
  std::string read(std::int64_t offset, int n);

 private:
  sqlite3* db_ = nullptr;
  sqlite3_blob* blob_ = nullptr;
  std::int64_t size_ = 0;
  std::string job_id_;
};

}  // namespace wheelset::server
