#include "result_reader.hpp"

#include <sqlite3.h>

#include <stdexcept>

#include "rpc_error.hpp"

namespace wheelset::server {

namespace {
constexpr int kReaderBusyTimeoutMs = 5000;  // as the store's: a checkpoint holding the WAL index briefly
}  // namespace

ResultReader::ResultReader(const std::string& store_path, std::int64_t rowid, const std::string& job_id)
    : job_id_(job_id) {
  if (sqlite3_open_v2(store_path.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error("job store '" + store_path + "': cannot open for reading the result of " + job_id + ": " + m);
  }
  sqlite3_busy_timeout(db_, kReaderBusyTimeoutMs);
  if (sqlite3_blob_open(db_, "main", "jobs", "result", rowid, 0, &blob_) != SQLITE_OK) {
    const std::string m = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    throw RpcError(grpc::StatusCode::NOT_FOUND, "the result of job '" + job_id + "' is no longer stored (" + m + ")");
  }
  size_ = sqlite3_blob_bytes(blob_);
}

ResultReader::~ResultReader() {
  sqlite3_blob_close(blob_);
  sqlite3_close(db_);
}

std::string ResultReader::read(std::int64_t offset, int n) {
  std::string out(static_cast<std::size_t>(n), '\0');
  const int rc = sqlite3_blob_read(blob_, out.data(), n, static_cast<int>(offset));
  if (rc != SQLITE_OK)
    throw std::runtime_error("job store: reading the result of " + job_id_ + " at byte " + std::to_string(offset) + ": " +
                             sqlite3_errmsg(db_));
  return out;
}

}  // namespace wheelset::server
