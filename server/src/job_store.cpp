// The job store's jobs and events (job_store.hpp); the schema is in store_schema.cpp, the
// evaluation cache in store_cache.cpp, retention and the size bounds in store_maintenance.cpp.
#include "job_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "log.hpp"
#include "result_chunks.hpp"
#include "result_reader.hpp"
#include "rpc_error.hpp"
#include "sqlite_statement.hpp"

namespace wheelset::server {

std::int64_t nowUnixMs() {
  using namespace std::chrono;
  return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

bool isTerminal(v1::JobState s) {
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED || s == v1::JOB_STATE_CANCELLED ||
         s == v1::JOB_STATE_INTERRUPTED;
}

namespace {

using sqlite::Stmt;
using sqlite::Transaction;

// The columns readJob reads, in order. The payloads are NULL unless asked for (:with_request,
// :max_result bytes), so that a summary never loads a result of 100 MB.
constexpr const char* kJobColumns =
    "job_id, kind, state, CASE WHEN :with_request THEN request END, "
    "CASE WHEN length(result) <= :max_result THEN result END, error_message, created_unix_ms, started_unix_ms, "
    "finished_unix_ms, last_sequence, rerun_of, model_version, ordinal, length(request), length(result), owner";
constexpr int kOrdinalColumn = 12, kRequestBytesColumn = 13, kResultBytesColumn = 14, kOwnerColumn = 15;

// A result larger than this makes its transition checkpoint the WAL at once (TRUNCATE), rather
// than leaving a WAL of its size until the next automatic checkpoint.
constexpr std::int64_t kLargeWriteBytes = 8LL << 20;

std::string stateText(v1::JobState s) { return v1::JobState_Name(s); }

}  // namespace

v1::Job JobStore::readJob(void* stmt, bool with_request, bool with_result) {
  auto& s = *static_cast<Stmt*>(stmt);
  v1::Job j;
  j.set_job_id(s.text(0));
  j.set_kind(static_cast<v1::JobKind>(s.integer(1)));
  j.set_state(static_cast<v1::JobState>(s.integer(2)));
  if (with_request && !s.isNull(3) && !j.mutable_request()->ParseFromString(s.text(3)))
    throw std::runtime_error("job store: unreadable request of " + j.job_id());
  if (with_result && !s.isNull(4) && !j.mutable_result()->ParseFromString(s.text(4)))
    throw std::runtime_error("job store: unreadable result of " + j.job_id());
  j.set_error_message(s.text(5));
  j.set_created_unix_ms(s.integer(6));
  j.set_started_unix_ms(s.integer(7));
  j.set_finished_unix_ms(s.integer(8));
  j.set_last_sequence(s.integer(9));
  j.set_rerun_of(s.text(10));
  j.set_model_version(s.text(11));
  j.set_owner(s.text(kOwnerColumn));
  if (!s.isNull(kResultBytesColumn)) j.set_result_bytes(s.integer(kResultBytesColumn));
  return j;
}

std::int64_t JobStore::appendEventLocked(const std::string& job_id, v1::JobEvent& event) {
  Stmt q(db_, "SELECT last_sequence, state FROM jobs WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) throw RpcError(grpc::StatusCode::NOT_FOUND, "no job " + job_id);
  const std::int64_t seq = q.integer(0) + 1;
  if (event.state() == v1::JOB_STATE_UNSPECIFIED) event.set_state(static_cast<v1::JobState>(q.integer(1)));
  event.set_job_id(job_id);
  event.set_sequence(seq);
  if (event.unix_ms() == 0) event.set_unix_ms(nowUnixMs());
  Stmt(db_, "INSERT INTO job_events(job_id, sequence, event) VALUES(?, ?, ?)")
      .bind(1, job_id).bind(2, seq).blob(3, event.SerializeAsString()).step();
  Stmt(db_, "UPDATE jobs SET last_sequence = ? WHERE job_id = ?").bind(1, seq).bind(2, job_id).step();
  return seq;
}

std::vector<std::string> JobStore::interruptRunning(const std::string& reason) {
  std::lock_guard lock(mutex_);
  std::vector<std::string> ids;
  {
    Stmt q(db_, "SELECT job_id FROM jobs WHERE state = ? ORDER BY ordinal");
    q.bind(1, static_cast<std::int64_t>(v1::JOB_STATE_RUNNING));
    while (q.step()) ids.push_back(q.text(0));
  }
  std::vector<std::string> interrupted;
  for (const auto& id : ids) {
    try {
      Transaction t(db_);
      Stmt(db_, "UPDATE jobs SET state = ?, error_message = ?, finished_unix_ms = ? WHERE job_id = ?")
          .bind(1, static_cast<std::int64_t>(v1::JOB_STATE_INTERRUPTED)).bind(2, reason).bind(3, nowUnixMs()).bind(4, id).step();
      v1::JobEvent e;
      e.set_state(v1::JOB_STATE_INTERRUPTED);
      e.set_message(reason);
      appendEventLocked(id, e);
      t.commit();
      interrupted.push_back(id);
    } catch (const std::exception& e) {
      // A full disk at start-up: the job stays RUNNING in the store (nothing runs it; the lock
      // keeps any other server away) and is interrupted at the next start-up.
      logLine({{"event", "job"}, {"job_id", id}, {"state", "JOB_STATE_RUNNING"},
               {"error", std::string("found running at start-up; INTERRUPTED could not be stored (") + e.what() +
                             "); retried at the next start-up"}});
    }
  }
  return interrupted;
}

std::vector<std::string> JobStore::queuedJobs() {
  std::lock_guard lock(mutex_);
  std::vector<std::string> ids;
  Stmt q(db_, "SELECT job_id FROM jobs WHERE state = ? ORDER BY ordinal");
  q.bind(1, static_cast<std::int64_t>(v1::JOB_STATE_QUEUED));
  while (q.step()) ids.push_back(q.text(0));
  return ids;
}

v1::Job JobStore::insert(v1::Job job) {
  std::lock_guard lock(mutex_);
  constexpr const char* kStillServing = "; new jobs are refused, quick calls are still served (free disk space or delete finished jobs)";
  const std::int64_t room = roomBytesLocked();
  if (room < kMinRoomForJobBytes)
    throw RpcError(grpc::StatusCode::UNAVAILABLE, "job store '" + path_ + "' is full: " + std::to_string(room) +
                                                      " bytes of room left, under the " +
                                                      std::to_string(kMinRoomForJobBytes) + " a new job needs" + kStillServing);
  try {
    return insertLocked(job);
  } catch (const StoreFullError& e) {
    throw RpcError(grpc::StatusCode::UNAVAILABLE, e.what() + std::string(kStillServing));
  }
}

v1::Job JobStore::insertLocked(v1::Job job) {
  Transaction t(db_);
  Stmt(db_,
       "INSERT INTO jobs(job_id, kind, state, request, created_unix_ms, rerun_of, model_version, owner) "
       "VALUES(?, ?, ?, ?, ?, ?, ?, ?)")
      .bind(1, job.job_id()).bind(2, static_cast<std::int64_t>(job.kind())).bind(3, static_cast<std::int64_t>(job.state()))
      .blob(4, job.request().SerializeAsString()).bind(5, job.created_unix_ms()).bind(6, job.rerun_of())
      .bind(7, job.model_version()).bind(8, job.owner()).step();
  v1::JobEvent e;
  e.set_state(job.state());
  e.set_message(job.rerun_of().empty() ? "accepted" : "accepted (re-run of " + job.rerun_of() + ")");
  job.set_last_sequence(appendEventLocked(job.job_id(), e));
  t.commit();
  return job;
}

void JobStore::erase(const std::string& job_id) {
  std::lock_guard lock(mutex_);
  Transaction t(db_);
  Stmt(db_, "DELETE FROM job_events WHERE job_id = ?").bind(1, job_id).step();
  Stmt(db_, "DELETE FROM jobs WHERE job_id = ?").bind(1, job_id).step();
  t.commit();
}

std::optional<v1::Job> JobStore::get(const std::string& job_id, bool with_payload) {
  std::lock_guard lock(mutex_);
  Stmt q(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE job_id = :job_id").c_str());
  q.bind(":job_id", job_id);
  q.bind(":with_request", with_payload ? 1 : 0).bind(":max_result", with_payload ? kMaxInlineResultBytes : -1);
  if (!q.step()) return std::nullopt;
  return readJob(&q, with_payload, with_payload);
}

bool JobStore::transition(const std::string& job_id, std::initializer_list<v1::JobState> from, v1::JobState to,
                          const std::string& message, const std::string* error, const v1::JobResult* result) {
  std::lock_guard lock(mutex_);
  Transaction t(db_);
  Stmt q(db_, "SELECT state FROM jobs WHERE job_id = ?");
  q.bind(1, job_id);
  if (!q.step()) throw RpcError(grpc::StatusCode::NOT_FOUND, "no job " + job_id);
  const auto current = static_cast<v1::JobState>(q.integer(0));
  bool allowed = false;
  for (auto s : from) allowed = allowed || s == current;
  if (!allowed) return false;
  const std::int64_t now = nowUnixMs();
  Stmt(db_, "UPDATE jobs SET state = ? WHERE job_id = ?").bind(1, static_cast<std::int64_t>(to)).bind(2, job_id).step();
  if (to == v1::JOB_STATE_RUNNING)
    Stmt(db_, "UPDATE jobs SET started_unix_ms = ? WHERE job_id = ?").bind(1, now).bind(2, job_id).step();
  if (isTerminal(to))
    Stmt(db_, "UPDATE jobs SET finished_unix_ms = ? WHERE job_id = ?").bind(1, now).bind(2, job_id).step();
  if (error) Stmt(db_, "UPDATE jobs SET error_message = ? WHERE job_id = ?").bind(1, *error).bind(2, job_id).step();
  std::int64_t result_bytes = 0;
  if (result) {
    const std::string bytes = result->SerializeAsString();
    result_bytes = static_cast<std::int64_t>(bytes.size());
    Stmt(db_, "UPDATE jobs SET result = ? WHERE job_id = ?").blob(1, bytes).bind(2, job_id).step();
  }
  v1::JobEvent e;
  e.set_state(to);
  e.set_unix_ms(now);
  e.set_message(message);
  appendEventLocked(job_id, e);
  t.commit();
  if (result_bytes > kLargeWriteBytes) checkpointLocked();
  return true;
}

v1::JobEvent JobStore::appendEvent(const std::string& job_id, v1::JobEvent event) {
  try {
    std::lock_guard lock(mutex_);
    Transaction t(db_);
    event.set_state(v1::JOB_STATE_UNSPECIFIED);  // the job's current state
    appendEventLocked(job_id, event);
    t.commit();
  } catch (const StoreFullError& e) {
    noteDroppedWrite("progress event", e);
    event.set_sequence(0);
  }
  return event;
}

std::vector<v1::JobEvent> JobStore::events(const std::string& job_id, std::int64_t after, int limit) {
  std::lock_guard lock(mutex_);
  std::vector<v1::JobEvent> out;
  Stmt q(db_, "SELECT event FROM job_events WHERE job_id = ? AND sequence > ? ORDER BY sequence LIMIT ?");
  q.bind(1, job_id).bind(2, after).bind(3, static_cast<std::int64_t>(limit));
  while (q.step()) {
    v1::JobEvent e;
    if (!e.ParseFromString(q.text(0))) throw std::runtime_error("job store: unreadable event of " + job_id);
    out.push_back(std::move(e));
  }
  return out;
}

JobStore::Page JobStore::list(const ListFilter& filter, int page_size, const std::string& page_token, bool with_payload) {
  std::int64_t before = INT64_MAX;
  if (!page_token.empty()) {
    char* end = nullptr;
    before = std::strtoll(page_token.c_str(), &end, 10);
    if (*end != '\0' || before <= 0)
      throw RpcError(grpc::StatusCode::INVALID_ARGUMENT,
                     "Invalid input. page_token = '" + page_token + "'. Violated constraint: a token from ListJobs");
  }
  std::lock_guard lock(mutex_);
  std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE ordinal < :before";
  if (filter.state != v1::JOB_STATE_UNSPECIFIED) sql += " AND state = :state";
  if (filter.kind != v1::JOB_KIND_UNSPECIFIED) sql += " AND kind = :kind";
  if (!filter.owner.empty()) sql += " AND owner = :owner";
  sql += " ORDER BY ordinal DESC LIMIT :limit";
  Stmt q(db_, sql.c_str());
  q.bind(":before", before);
  if (filter.state != v1::JOB_STATE_UNSPECIFIED) q.bind(":state", static_cast<std::int64_t>(filter.state));
  if (filter.kind != v1::JOB_KIND_UNSPECIFIED) q.bind(":kind", static_cast<std::int64_t>(filter.kind));
  if (!filter.owner.empty()) q.bind(":owner", filter.owner);
  q.bind(":limit", static_cast<std::int64_t>(page_size) + 1);  // one more: is there a next page?
  q.bind(":with_request", with_payload ? 1 : 0).bind(":max_result", with_payload ? kMaxInlineResultBytes : -1);
  Page p;
  std::int64_t last = 0, payload = 0;
  while (q.step()) {
    const std::int64_t request_bytes = q.integer(kRequestBytesColumn);
    const std::int64_t inline_result = q.isNull(4) ? 0 : q.integer(kResultBytesColumn);
    bool with_result = with_payload;
    if (with_payload && payload + request_bytes + inline_result > kMaxPagePayloadBytes) {
      if (!p.jobs.empty()) {  // the page is full: this job starts the next one
        p.next_page_token = std::to_string(last);
        break;
      }
      with_result = request_bytes + inline_result <= kMaxPagePayloadBytes;  // the first job: its request at least
    }
    if (static_cast<int>(p.jobs.size()) == page_size) {
      p.next_page_token = std::to_string(last);
      break;
    }
    p.jobs.push_back(readJob(&q, with_payload, with_result));
    payload += with_payload ? request_bytes + (with_result ? inline_result : 0) : 0;
    last = q.integer(kOrdinalColumn);
  }
  return p;
}

JobStore::Deleted JobStore::remove(const std::string& job_id) {
  std::lock_guard lock(mutex_);
  Deleted d = removeLocked(job_id);
  try {  // the deleted result's pages back to the file system, the WAL cut back
    sqlite::exec(db_, "PRAGMA incremental_vacuum");
    checkpointLocked();
  } catch (const std::exception& e) {
    noteDroppedWrite("giving back the space of a deleted job", e);  // the job is deleted regardless
  }
  return d;
}

JobStore::Deleted JobStore::removeLocked(const std::string& job_id) {
  Transaction t(db_);
  Deleted d;
  {
    Stmt q(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE job_id = :job_id").c_str());
    q.bind(":job_id", job_id);
    q.bind(":with_request", 0).bind(":max_result", -1);
    if (!q.step()) throw RpcError(grpc::StatusCode::NOT_FOUND, "no job '" + job_id + "'");
    d.job = readJob(&q, false, false);
  }
  if (!isTerminal(d.job.state()))
    throw RpcError(grpc::StatusCode::FAILED_PRECONDITION,
                   "job " + job_id + " is " + stateText(d.job.state()) +
                       "; only a finished job (succeeded, failed, cancelled or interrupted) can be deleted: cancel it first");
  Stmt(db_, "DELETE FROM job_events WHERE job_id = ?").bind(1, job_id).step();
  d.events = sqlite3_changes(db_);
  Stmt(db_, "DELETE FROM jobs WHERE job_id = ?").bind(1, job_id).step();
  t.commit();
  return d;
}

std::unique_ptr<ResultReader> JobStore::openResult(const std::string& job_id) {
  std::int64_t rowid = 0;
  {
    std::lock_guard lock(mutex_);
    Stmt q(db_, "SELECT ordinal, state, result IS NULL FROM jobs WHERE job_id = ?");
    q.bind(1, job_id);
    if (!q.step()) throw RpcError(grpc::StatusCode::NOT_FOUND, "no job '" + job_id + "'");
    if (q.integer(2) != 0) {
      const auto state = static_cast<v1::JobState>(q.integer(1));
      throw RpcError(grpc::StatusCode::FAILED_PRECONDITION,
                     "job " + job_id + " is " + stateText(state) + " and has no result" +
                         (isTerminal(state) ? "" : " yet; watch it to its end (WatchJob)"));
    }
    rowid = q.integer(0);
  }
  // Its own connection: the stream reads without holding the store's mutex.
  return std::make_unique<ResultReader>(path_, rowid, job_id);
}

}  // namespace wheelset::server
