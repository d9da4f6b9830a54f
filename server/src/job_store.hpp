#pragma once
// The server's persistent store (SQLite, WAL mode, synchronous=NORMAL: a committed transaction
// survives a crash of the process, ENGINEERING.md §5). One connection, serialised by a mutex
// (SQLite's single writer); GetJobResult streams read through connections of their own
// (result_reader.hpp). One process per store: the store is locked (store_lock.hpp) before
// SQLite opens it.
//
// Schema (version 3; store_schema.cpp creates it, or migrates a version-1 or -2 store keeping its rows):
//   jobs(ordinal INTEGER PRIMARY KEY AUTOINCREMENT, job_id TEXT UNIQUE, kind INTEGER, state INTEGER,
//        request BLOB  -- serialised wheelset.v1.JobRequest
//        result BLOB   -- serialised wheelset.v1.JobResult, NULL until there is one
//        error_message TEXT, created_unix_ms, started_unix_ms, finished_unix_ms INTEGER,
//        last_sequence INTEGER, rerun_of TEXT, model_version TEXT,
//        owner TEXT -- version 3: the user who started it ('' for older jobs and an open server))
//   job_events(job_id TEXT, sequence INTEGER, event BLOB -- serialised wheelset.v1.JobEvent;
//              PRIMARY KEY (job_id, sequence))
//   evaluations(cache_key TEXT PRIMARY KEY -- FNV-1a 64 of the three columns below, hex
//               model_version TEXT, case_json TEXT, outputs TEXT, -- compared on lookup
//               output_values TEXT -- "name=value" lines, 17 digits, created_unix_ms INTEGER,
//               last_used_unix_ms INTEGER -- version 2: set on every store and hit, strictly
//               increasing; the least recently used entries are evicted beyond the bound)
//   users(name TEXT PRIMARY KEY, role TEXT, token_sha256 TEXT UNIQUE, created_unix_ms,
//         revoked_unix_ms INTEGER -- 0 = active) -- version 3; users.hpp reads and writes it
//   meta(key TEXT PRIMARY KEY, value TEXT)  -- schema_version
// A state change and the event announcing it are written in one transaction. New stores use
// incremental auto-vacuum, so that deleting jobs gives the space back to the file system.
//
// Bounds (StoreOptions): finished jobs are deleted after a retention period and, oldest first,
// while the store exceeds a size; the evaluation cache keeps a number of entries; the WAL is cut
// back after large writes (journal_size_limit and TRUNCATE checkpoints). A full disk (or the
// test hook's page limit) refuses new jobs with UNAVAILABLE and drops cache writes and progress
// events (logged); state changes are never dropped: they fail and the caller acts on it.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "store_lock.hpp"
#include "wheelset/v1/wheelset.pb.h"

struct sqlite3;

namespace wheelset::server {

class ResultReader;

std::int64_t nowUnixMs();
bool isTerminal(v1::JobState s);

/// SQLite said SQLITE_FULL: the disk is full, or the store reached its page limit.
class StoreFullError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StoreOptions {
  static constexpr std::int64_t kDayMs = 24LL * 3600 * 1000;
  static constexpr std::int64_t kMiB = 1LL << 20;
  /// Finished jobs older than this (by their finish time) are deleted by applyRetention.
  std::int64_t retain_ms = 30 * kDayMs;
  /// While the store (pages in use + WAL) is larger, applyRetention deletes the oldest finished
  /// jobs. 4 GiB: a few dozen of the largest results on a machine with room for many more.
  std::int64_t max_store_bytes = 4096 * kMiB;
  /// Evaluation-cache entries kept (an entry is about a kilobyte: the resolved case's JSON);
  /// beyond, the least recently used are evicted.
  std::int64_t cache_entries = 100000;
  /// Test hook: SQLite's max_page_count for this connection (0 = SQLite's default), so that a
  /// test can fill the store as a full disk would.
  std::int64_t max_pages = 0;
};

class JobStore {
 public:
  static constexpr int kSchemaVersion = 3;
  /// Room a new job needs in the store and on its disk: its request, its events and a modest
  /// result. A larger result that does not fit fails the job's final write (the job is then
  /// FAILED without it); below this, new jobs are refused (UNAVAILABLE).
  static constexpr std::int64_t kMinRoomForJobBytes = 4LL << 20;
  /// Jobs finished this recently are not deleted to meet max_store_bytes, so that the client
  /// that watched a job can still fetch its result.
  static constexpr std::int64_t kSizeEvictionGraceMs = 10LL * 60 * 1000;

  /// Locks the store (StoreLockedError when another process has it), opens or creates it and
  /// migrates a version-1 or version-2 store.
  explicit JobStore(const std::string& path, StoreOptions options = {});
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  const std::string& path() const { return path_; }
  const StoreOptions& options() const { return options_; }

  /// Start-up recovery: every RUNNING job becomes INTERRUPTED (with an event saying so).
  /// Returns the ids of the jobs interrupted; one whose change cannot be stored (a full disk) is
  /// logged and stays RUNNING until the next start-up.
  std::vector<std::string> interruptRunning(const std::string& reason);
  /// Ids of the QUEUED jobs, oldest first (to be queued again after a restart).
  std::vector<std::string> queuedJobs();

  /// Inserts a new job (state, request, times as given); its first event (sequence 1) says it
  /// was accepted. Returns the job with last_sequence set. RpcError UNAVAILABLE (naming the store
  /// and the reason) when the store or its disk has no room for a job.
  v1::Job insert(v1::Job job);
  /// Removes a job that was never accepted (the queue was full).
  void erase(const std::string& job_id);
  /// The job; with_payload: its request, and its result when at most kMaxInlineResultBytes
  /// (result_chunks.hpp). result_bytes is set whenever there is a result.
  std::optional<v1::Job> get(const std::string& job_id, bool with_payload = true);

  /// Moves a job from one of `from` to `to` (stamping started/finished times, setting the
  /// error and the result when given) and appends an event with the new state and `message`.
  /// Returns false, changing nothing, when the job is not in one of `from`. Throws when the
  /// write fails (StoreFullError for a full store), changing nothing.
  bool transition(const std::string& job_id, std::initializer_list<v1::JobState> from, v1::JobState to,
                  const std::string& message, const std::string* error = nullptr,
                  const v1::JobResult* result = nullptr);
  /// Appends a progress event (sequence = last + 1, state = the job's current state). While the
  /// store is full the event is dropped and logged (sequence 0 returned): progress is not state.
  v1::JobEvent appendEvent(const std::string& job_id, v1::JobEvent event);
  /// Events with sequence > after, in order, at most `limit`.
  std::vector<v1::JobEvent> events(const std::string& job_id, std::int64_t after, int limit = 1000);

  struct Page {
    std::vector<v1::Job> jobs;
    std::string next_page_token;
  };
  /// Which jobs a listing holds: UNSPECIFIED state or kind and an empty owner match every job.
  struct ListFilter {
    v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
    v1::JobKind kind = v1::JOB_KIND_UNSPECIFIED;
    std::string owner;
  };
  /// The jobs the filter matches, newest first; page_token "" or from the previous page (of the
  /// same filter). With payloads, the page's requests and inline results stay within
  /// kMaxPagePayloadBytes: the page ends before the job that would exceed it (its first job
  /// always has its request).
  Page list(const ListFilter& filter, int page_size, const std::string& page_token, bool with_payload);
  /// Jobs in one state (UNSPECIFIED: all).
  Page list(v1::JobState state, int page_size, const std::string& page_token, bool with_payload) {
    return list(ListFilter{state, v1::JOB_KIND_UNSPECIFIED, ""}, page_size, page_token, with_payload);
  }

  struct Deleted {
    v1::Job job;  // as it was, without request and result
    std::int64_t events = 0;
  };
  /// Deletes a finished job with its events and result. RpcError NOT_FOUND for an unknown job,
  /// FAILED_PRECONDITION (naming the state) for a queued or running one.
  Deleted remove(const std::string& job_id);
  /// The stored result for streaming. RpcError NOT_FOUND for an unknown job, FAILED_PRECONDITION
  /// (naming the state) for a job without a result.
  std::unique_ptr<ResultReader> openResult(const std::string& job_id);

  struct Retention {
    std::vector<std::string> deleted_by_age, deleted_by_size;
    std::int64_t store_bytes = 0;  // after
    bool over_bound = false;       // still above max_store_bytes: nothing more may be deleted
  };
  /// Deletes the finished jobs older than retain_ms, then the oldest finished ones (not those
  /// finished within kSizeEvictionGraceMs) while the store exceeds max_store_bytes; gives the
  /// space back (incremental vacuum) and truncates the WAL. Best effort: a failed deletion stops
  /// it and is logged.
  Retention applyRetention(std::int64_t now_unix_ms);
  /// Pages in use times the page size, plus the WAL file.
  std::int64_t sizeBytes();
  /// Room left for writes: the page limit's and the disk's, the smaller.
  std::int64_t roomBytes();
  std::int64_t cacheEntries();

  /// The evaluation cache: values by (model version, case JSON, outputs). A hit marks the entry
  /// used; storing evicts the least recently used beyond cache_entries. Both write best effort:
  /// a failed cache write is logged and never fails the caller.
  std::optional<std::map<std::string, double>> cachedValues(const std::string& model_version,
                                                             const std::string& case_json, const std::string& outputs);
  void storeValues(const std::string& model_version, const std::string& case_json, const std::string& outputs,
                   const std::map<std::string, double>& values);
  static std::string cacheKey(const std::string& model_version, const std::string& case_json, const std::string& outputs);

 private:
  void openSchema();  // store_schema.cpp
  void migrateFrom1();
  void migrateFrom2();
  v1::Job readJob(void* stmt, bool with_request, bool with_result);
  std::int64_t appendEventLocked(const std::string& job_id, v1::JobEvent& event);
  Deleted removeLocked(const std::string& job_id);
  v1::Job insertLocked(v1::Job job);
  std::int64_t sizeBytesLocked();
  std::int64_t usedPageBytesLocked();
  std::int64_t roomBytesLocked();
  void checkpointLocked();
  void evictCacheLocked();
  std::int64_t nextUseLocked();
  /// A dropped best-effort write, logged (the first and then one in kLogEveryFailures).
  void noteDroppedWrite(const char* what, const std::exception& e);

  StoreLock lock_;  // first: taken before SQLite opens the file, released after it is closed
  std::string path_;
  StoreOptions options_;
  std::mutex mutex_;
  sqlite3* db_ = nullptr;
  std::int64_t cache_count_ = 0;  // rows of evaluations
  std::int64_t use_clock_ = 0;    // the last last_used_unix_ms handed out
  std::int64_t dropped_writes_ = 0;
};

}  // namespace wheelset::server
