#include "job_store.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "rpc_error.hpp"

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

constexpr int kBusyTimeoutMs = 5000;  // another process (or a checkpoint) holding the lock
constexpr int kSchemaVersion = 1;

// A prepared statement, finalised on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK)
      throw std::runtime_error(std::string("job store: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, const std::string& v) {
    check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& blob(int i, const std::string& v) {
    check(sqlite3_bind_blob(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& bind(int i, std::int64_t v) {
    check(sqlite3_bind_int64(s_, i, v));
    return *this;
  }
  Stmt& null(int i) {
    check(sqlite3_bind_null(s_, i));
    return *this;
  }
  /// true: a row is available; false: done.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("job store: ") + sqlite3_errmsg(db_));
  }
  std::int64_t integer(int col) { return sqlite3_column_int64(s_, col); }
  std::string text(int col) {
    const void* p = sqlite3_column_blob(s_, col);
    const int n = sqlite3_column_bytes(s_, col);
    return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string();
  }
  bool isNull(int col) { return sqlite3_column_type(s_, col) == SQLITE_NULL; }
  sqlite3_stmt* get() { return s_; }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) throw std::runtime_error(std::string("job store: ") + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { run("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    run("COMMIT");
    done_ = true;
  }

 private:
  void run(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string m = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error("job store: " + m);
    }
  }
  sqlite3* db_;
  bool done_ = false;
};

constexpr const char* kJobColumns =
    "job_id, kind, state, request, result, error_message, created_unix_ms, started_unix_ms, finished_unix_ms, "
    "last_sequence, rerun_of, model_version, ordinal";

}  // namespace

JobStore::JobStore(const std::string& path) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("job store: cannot open '" + path + "': " + m);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  {
    Stmt wal(db_, "PRAGMA journal_mode=WAL");
    if (!wal.step() || wal.text(0) != "wal") throw std::runtime_error("job store: '" + path + "' cannot use WAL mode");
  }
  exec("PRAGMA synchronous=NORMAL");
  exec("PRAGMA foreign_keys=ON");
  exec(
      "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
      "CREATE TABLE IF NOT EXISTS jobs("
      " ordinal INTEGER PRIMARY KEY AUTOINCREMENT, job_id TEXT NOT NULL UNIQUE, kind INTEGER NOT NULL,"
      " state INTEGER NOT NULL, request BLOB NOT NULL, result BLOB, error_message TEXT NOT NULL DEFAULT '',"
      " created_unix_ms INTEGER NOT NULL, started_unix_ms INTEGER NOT NULL DEFAULT 0,"
      " finished_unix_ms INTEGER NOT NULL DEFAULT 0, last_sequence INTEGER NOT NULL DEFAULT 0,"
      " rerun_of TEXT NOT NULL DEFAULT '', model_version TEXT NOT NULL);"
      "CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs(state, ordinal);"
      "CREATE TABLE IF NOT EXISTS job_events(job_id TEXT NOT NULL REFERENCES jobs(job_id) ON DELETE CASCADE,"
      " sequence INTEGER NOT NULL, event BLOB NOT NULL, PRIMARY KEY(job_id, sequence)) WITHOUT ROWID;"
      "CREATE TABLE IF NOT EXISTS evaluations(cache_key TEXT PRIMARY KEY, model_version TEXT NOT NULL,"
      " case_json TEXT NOT NULL, outputs TEXT NOT NULL, output_values TEXT NOT NULL, created_unix_ms INTEGER NOT NULL);");
  Stmt v(db_, "SELECT value FROM meta WHERE key = 'schema_version'");
  if (v.step()) {
    if (v.text(0) != std::to_string(kSchemaVersion))
      throw std::runtime_error("job store: '" + path + "' has schema version " + v.text(0) + ", this server reads " +
                               std::to_string(kSchemaVersion));
  } else {
    Stmt(db_, "INSERT INTO meta(key, value) VALUES('schema_version', ?)").bind(1, std::to_string(kSchemaVersion)).step();
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    std::string m = err ? err : "?";
    sqlite3_free(err);
    throw std::runtime_error("job store: " + m);
  }
}

v1::Job JobStore::readJob(void* stmt, bool with_payload) {
  auto& s = *static_cast<Stmt*>(stmt);
  v1::Job j;
  j.set_job_id(s.text(0));
  j.set_kind(static_cast<v1::JobKind>(s.integer(1)));
  j.set_state(static_cast<v1::JobState>(s.integer(2)));
  if (with_payload) {
    if (!j.mutable_request()->ParseFromString(s.text(3))) throw std::runtime_error("job store: unreadable request of " + j.job_id());
    if (!s.isNull(4) && !j.mutable_result()->ParseFromString(s.text(4)))
      throw std::runtime_error("job store: unreadable result of " + j.job_id());
  }
  j.set_error_message(s.text(5));
  j.set_created_unix_ms(s.integer(6));
  j.set_started_unix_ms(s.integer(7));
  j.set_finished_unix_ms(s.integer(8));
  j.set_last_sequence(s.integer(9));
  j.set_rerun_of(s.text(10));
  j.set_model_version(s.text(11));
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
  for (const auto& id : ids) {
    Transaction t(db_);
    Stmt(db_, "UPDATE jobs SET state = ?, error_message = ?, finished_unix_ms = ? WHERE job_id = ?")
        .bind(1, static_cast<std::int64_t>(v1::JOB_STATE_INTERRUPTED)).bind(2, reason).bind(3, nowUnixMs()).bind(4, id).step();
    v1::JobEvent e;
    e.set_state(v1::JOB_STATE_INTERRUPTED);
    e.set_message(reason);
    appendEventLocked(id, e);
    t.commit();
  }
  return ids;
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
  Transaction t(db_);
  Stmt(db_,
       "INSERT INTO jobs(job_id, kind, state, request, created_unix_ms, rerun_of, model_version) "
       "VALUES(?, ?, ?, ?, ?, ?, ?)")
      .bind(1, job.job_id()).bind(2, static_cast<std::int64_t>(job.kind())).bind(3, static_cast<std::int64_t>(job.state()))
      .blob(4, job.request().SerializeAsString()).bind(5, job.created_unix_ms()).bind(6, job.rerun_of())
      .bind(7, job.model_version()).step();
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
  Stmt q(db_, (std::string("SELECT ") + kJobColumns + " FROM jobs WHERE job_id = ?").c_str());
  q.bind(1, job_id);
  if (!q.step()) return std::nullopt;
  return readJob(&q, with_payload);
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
  if (result)
    Stmt(db_, "UPDATE jobs SET result = ? WHERE job_id = ?").blob(1, result->SerializeAsString()).bind(2, job_id).step();
  v1::JobEvent e;
  e.set_state(to);
  e.set_unix_ms(now);
  e.set_message(message);
  appendEventLocked(job_id, e);
  t.commit();
  return true;
}

v1::JobEvent JobStore::appendEvent(const std::string& job_id, v1::JobEvent event) {
  std::lock_guard lock(mutex_);
  Transaction t(db_);
  event.set_state(v1::JOB_STATE_UNSPECIFIED);  // the job's current state
  appendEventLocked(job_id, event);
  t.commit();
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

JobStore::Page JobStore::list(v1::JobState state, int page_size, const std::string& page_token, bool with_payload) {
  std::int64_t before = INT64_MAX;
  if (!page_token.empty()) {
    char* end = nullptr;
    before = std::strtoll(page_token.c_str(), &end, 10);
    if (*end != '\0' || before <= 0)
      throw RpcError(grpc::StatusCode::INVALID_ARGUMENT,
                     "Invalid input. page_token = '" + page_token + "'. Violated constraint: a token from ListJobs");
  }
  std::lock_guard lock(mutex_);
  std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE ordinal < ?" +
                    (state == v1::JOB_STATE_UNSPECIFIED ? "" : " AND state = ?") + " ORDER BY ordinal DESC LIMIT ?";
  Stmt q(db_, sql.c_str());
  int i = 1;
  q.bind(i++, before);
  if (state != v1::JOB_STATE_UNSPECIFIED) q.bind(i++, static_cast<std::int64_t>(state));
  q.bind(i, static_cast<std::int64_t>(page_size) + 1);  // one more: is there a next page?
  Page p;
  std::int64_t last = 0;
  while (q.step()) {
    if (static_cast<int>(p.jobs.size()) == page_size) {
      p.next_page_token = std::to_string(last);
      break;
    }
    p.jobs.push_back(readJob(&q, with_payload));
    last = q.integer(12);
  }
  return p;
}

std::string JobStore::cacheKey(const std::string& model_version, const std::string& case_json, const std::string& outputs) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator (never a byte of UTF-8 text)
    h *= 1099511628211ull;
  };
  mix(model_version);
  mix(case_json);
  mix(outputs);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<std::map<std::string, double>> JobStore::cachedValues(const std::string& model_version,
                                                                     const std::string& case_json,
                                                                     const std::string& outputs) {
  std::lock_guard lock(mutex_);
  Stmt q(db_, "SELECT model_version, case_json, outputs, output_values FROM evaluations WHERE cache_key = ?");
  q.bind(1, cacheKey(model_version, case_json, outputs));
  if (!q.step()) return std::nullopt;
  if (q.text(0) != model_version || q.text(1) != case_json || q.text(2) != outputs) return std::nullopt;  // collision
  std::map<std::string, double> values;
  std::istringstream in(q.text(3));
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) return std::nullopt;
    values[line.substr(0, eq)] = std::strtod(line.c_str() + eq + 1, nullptr);
  }
  return values;
}

void JobStore::storeValues(const std::string& model_version, const std::string& case_json, const std::string& outputs,
                           const std::map<std::string, double>& values) {
  std::string text;
  char buf[64];
  for (const auto& [k, v] : values) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    text += k + "=" + buf + "\n";
  }
  std::lock_guard lock(mutex_);
  Stmt(db_,
       "INSERT OR REPLACE INTO evaluations(cache_key, model_version, case_json, outputs, output_values, created_unix_ms) "
       "VALUES(?, ?, ?, ?, ?, ?)")
      .bind(1, cacheKey(model_version, case_json, outputs)).bind(2, model_version).bind(3, case_json).bind(4, outputs)
      .bind(5, text).bind(6, nowUnixMs()).step();
}

}  // namespace wheelset::server
