#pragma once
// The server's persistent store (SQLite, WAL mode, synchronous=NORMAL: a committed transaction
// survives a crash of the process, ENGINEERING.md §5). One connection, serialised by a mutex
// (SQLite's single writer).
//
// Schema (version 1):
//   jobs(ordinal INTEGER PRIMARY KEY AUTOINCREMENT, job_id TEXT UNIQUE, kind INTEGER, state INTEGER,
//        request BLOB  -- serialised wheelset.v1.JobRequest
//        result BLOB   -- serialised wheelset.v1.JobResult, NULL until there is one
//        error_message TEXT, created_unix_ms, started_unix_ms, finished_unix_ms INTEGER,
//        last_sequence INTEGER, rerun_of TEXT, model_version TEXT)
//   job_events(job_id TEXT, sequence INTEGER, event BLOB -- serialised wheelset.v1.JobEvent;
//              PRIMARY KEY (job_id, sequence))
//   evaluations(cache_key TEXT PRIMARY KEY -- FNV-1a 64 of the three columns below, hex
//               model_version TEXT, case_json TEXT, outputs TEXT, -- compared on lookup
//               output_values TEXT -- "name=value" lines, 17 digits, created_unix_ms INTEGER)
//   meta(key TEXT PRIMARY KEY, value TEXT)  -- schema_version
// A state change and the event announcing it are written in one transaction.

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/v1/wheelset.pb.h"

struct sqlite3;

namespace wheelset::server {

std::int64_t nowUnixMs();
bool isTerminal(v1::JobState s);

class JobStore {
 public:
  explicit JobStore(const std::string& path);
  ~JobStore();
  JobStore(const JobStore&) = delete;
  JobStore& operator=(const JobStore&) = delete;

  /// Start-up recovery: every RUNNING job becomes INTERRUPTED (with an event saying so).
  /// Returns the ids of the jobs interrupted.
  std::vector<std::string> interruptRunning(const std::string& reason);
  /// Ids of the QUEUED jobs, oldest first (to be queued again after a restart).
  std::vector<std::string> queuedJobs();

  /// Inserts a new job (state, request, times as given); its first event (sequence 1) says it
  /// was accepted. Returns the job with last_sequence set.
  v1::Job insert(v1::Job job);
  /// Removes a job that was never accepted (the queue was full).
  void erase(const std::string& job_id);
  std::optional<v1::Job> get(const std::string& job_id, bool with_payload = true);

  /// Moves a job from one of `from` to `to` (stamping started/finished times, setting the
  /// error and the result when given) and appends an event with the new state and `message`.
  /// Returns false, changing nothing, when the job is not in one of `from`.
  bool transition(const std::string& job_id, std::initializer_list<v1::JobState> from, v1::JobState to,
                  const std::string& message, const std::string* error = nullptr,
                  const v1::JobResult* result = nullptr);
  /// Appends a progress event (sequence = last + 1, state = the job's current state).
  v1::JobEvent appendEvent(const std::string& job_id, v1::JobEvent event);
  /// Events with sequence > after, in order, at most `limit`.
  std::vector<v1::JobEvent> events(const std::string& job_id, std::int64_t after, int limit = 1000);

  struct Page {
    std::vector<v1::Job> jobs;
    std::string next_page_token;
  };
  /// Newest first; state UNSPECIFIED = all; page_token "" or from the previous page.
  Page list(v1::JobState state, int page_size, const std::string& page_token, bool with_payload);

  /// The evaluation cache: values by (model version, case JSON, outputs).
  std::optional<std::map<std::string, double>> cachedValues(const std::string& model_version,
                                                             const std::string& case_json, const std::string& outputs);
  void storeValues(const std::string& model_version, const std::string& case_json, const std::string& outputs,
                   const std::map<std::string, double>& values);
  static std::string cacheKey(const std::string& model_version, const std::string& case_json, const std::string& outputs);

 private:
  void exec(const char* sql);
  v1::Job readJob(void* stmt, bool with_payload);
  std::int64_t appendEventLocked(const std::string& job_id, v1::JobEvent& event);

  std::mutex mutex_;
  sqlite3* db_ = nullptr;
};

}  // namespace wheelset::server
