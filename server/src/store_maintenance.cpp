// The job store's bounds (job_store.hpp): retention of finished jobs by age and by the store's
// size, the room left for writes, WAL checkpoints, and the log of dropped best-effort writes.
#include <sqlite3.h>

#include <filesystem>
#include <system_error>

#include "job_store.hpp"
#include "log.hpp"
#include "sqlite_statement.hpp"

namespace wheelset::server {

namespace {

using sqlite::Stmt;

constexpr int kBusyTimeoutMs = 5000;  // as store_schema.cpp's, restored after a checkpoint
// A dropped write is logged the first time and then once per this many, so that a full disk
// under a 30 000-case study gives a handful of lines, not one per case.
constexpr std::int64_t kLogEveryFailures = 1000;

constexpr const char* kFinishedStates = "(3, 4, 5, 6)";  // SUCCEEDED, FAILED, CANCELLED, INTERRUPTED
static_assert(v1::JOB_STATE_SUCCEEDED == 3 && v1::JOB_STATE_FAILED == 4 && v1::JOB_STATE_CANCELLED == 5 &&
              v1::JOB_STATE_INTERRUPTED == 6);

std::int64_t fileBytes(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? 0 : static_cast<std::int64_t>(n);
}

}  // namespace

void JobStore::noteDroppedWrite(const char* what, const std::exception& e) {
  const std::int64_t n = ++dropped_writes_;
  if (n == 1 || n % kLogEveryFailures == 0)
    logLine({{"event", "store_write_dropped"}, {"store", path_}, {"what", what}, {"error", e.what()},
             {"dropped_so_far", n}});
}

std::int64_t JobStore::usedPageBytesLocked() {
  const std::int64_t page = sqlite::integerOf(db_, "PRAGMA page_size");
  return (sqlite::integerOf(db_, "PRAGMA page_count") - sqlite::integerOf(db_, "PRAGMA freelist_count")) * page;
}

std::int64_t JobStore::sizeBytesLocked() { return usedPageBytesLocked() + fileBytes(path_ + "-wal"); }

std::int64_t JobStore::sizeBytes() {
  std::lock_guard lock(mutex_);
  return sizeBytesLocked();
}

std::int64_t JobStore::roomBytesLocked() {
  const std::int64_t page = sqlite::integerOf(db_, "PRAGMA page_size");
  const std::int64_t pages_left = sqlite::integerOf(db_, "PRAGMA max_page_count") -
                                  sqlite::integerOf(db_, "PRAGMA page_count") +
                                  sqlite::integerOf(db_, "PRAGMA freelist_count");
  std::int64_t room = pages_left * page;
  std::error_code ec;
  const auto dir = std::filesystem::absolute(path_, ec).parent_path();
  const auto space = std::filesystem::space(dir, ec);
  if (!ec) room = std::min(room, static_cast<std::int64_t>(space.available));
  return room;
}

std::int64_t JobStore::roomBytes() {
  std::lock_guard lock(mutex_);
  return roomBytesLocked();
}

// Copies the WAL into the store and truncates it to zero bytes. Without waiting: a result stream
// reading an older snapshot makes it SQLITE_BUSY, and the WAL is then cut back by
// journal_size_limit at the next reset instead.
void JobStore::checkpointLocked() {
  sqlite3_busy_timeout(db_, 0);
  int log_frames = 0, copied = 0;
  (void)sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, &log_frames, &copied);
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
}

JobStore::Retention JobStore::applyRetention(std::int64_t now_unix_ms) {
  std::lock_guard lock(mutex_);
  Retention r;
  // Finished jobs whose finish time is before `cutoff`, in `order`, at most `limit`.
  const auto finishedBefore = [&](std::int64_t cutoff, const char* order, std::int64_t limit) {
    std::vector<std::string> ids;
    Stmt q(db_, (std::string("SELECT job_id FROM jobs WHERE state IN ") + kFinishedStates +
                 " AND finished_unix_ms < ? ORDER BY " + order + " LIMIT ?")
                    .c_str());
    q.bind(1, cutoff).bind(2, limit);
    while (q.step()) ids.push_back(q.text(0));
    return ids;
  };
  try {
    for (const auto& id : finishedBefore(now_unix_ms - options_.retain_ms, "ordinal", INT64_MAX)) {
      removeLocked(id);
      r.deleted_by_age.push_back(id);
    }
    // The WAL as it is after a checkpoint (empty, unless a result stream holds an old snapshot):
    // the deletions below write their freed pages into it, which the checkpoint after them
    // removes again, so they are not counted while deciding how many jobs to delete.
    checkpointLocked();
    const std::int64_t wal = fileBytes(path_ + "-wal");
    while (usedPageBytesLocked() + wal > options_.max_store_bytes) {
      const auto oldest = finishedBefore(now_unix_ms - kSizeEvictionGraceMs, "finished_unix_ms, ordinal", 1);
      if (oldest.empty()) {
        r.over_bound = true;
        break;
      }
      removeLocked(oldest.front());
      r.deleted_by_size.push_back(oldest.front());
    }
    if (!r.deleted_by_age.empty() || !r.deleted_by_size.empty()) {
      sqlite::exec(db_, "PRAGMA incremental_vacuum");  // a no-op on a version-1 store without auto-vacuum
      checkpointLocked();
    }
  } catch (const std::exception& e) {
    noteDroppedWrite("retention", e);
  }
  r.store_bytes = sizeBytesLocked();
  return r;
}

}  // namespace wheelset::server
