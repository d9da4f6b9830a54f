// The job store's file: opened after its lock, set up (WAL, limits) and given the schema of
// version 3, or migrated to it from version 1 or 2 keeping every row (job_store.hpp has the schema).
#include <sqlite3.h>

#include "job_store.hpp"
#include "log.hpp"
#include "sqlite_statement.hpp"

namespace wheelset::server {

namespace {

using sqlite::exec;
using sqlite::Stmt;
using sqlite::Transaction;

constexpr int kBusyTimeoutMs = 5000;  // another connection (a result stream) or a checkpoint holding a lock
// The WAL is cut back to this size when a checkpoint resets it; without a limit it keeps the size
// of the largest transaction ever written (a 144 MB result left a 146 MB WAL).
constexpr const char* kJournalSizeLimit = "PRAGMA journal_size_limit = 67108864";  // 64 MiB

// The users table of version 3 (users.hpp).
constexpr const char* kUsersTable =
    "CREATE TABLE IF NOT EXISTS users(name TEXT PRIMARY KEY, role TEXT NOT NULL, token_sha256 TEXT NOT NULL UNIQUE,"
    " created_unix_ms INTEGER NOT NULL, revoked_unix_ms INTEGER NOT NULL DEFAULT 0);";

constexpr const char* kSchemaV3 =
    "CREATE TABLE IF NOT EXISTS jobs("
    " ordinal INTEGER PRIMARY KEY AUTOINCREMENT, job_id TEXT NOT NULL UNIQUE, kind INTEGER NOT NULL,"
    " state INTEGER NOT NULL, request BLOB NOT NULL, result BLOB, error_message TEXT NOT NULL DEFAULT '',"
    " created_unix_ms INTEGER NOT NULL, started_unix_ms INTEGER NOT NULL DEFAULT 0,"
    " finished_unix_ms INTEGER NOT NULL DEFAULT 0, last_sequence INTEGER NOT NULL DEFAULT 0,"
    " rerun_of TEXT NOT NULL DEFAULT '', model_version TEXT NOT NULL, owner TEXT NOT NULL DEFAULT '');"
    "CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs(state, ordinal);"
    "CREATE TABLE IF NOT EXISTS job_events(job_id TEXT NOT NULL REFERENCES jobs(job_id) ON DELETE CASCADE,"
    " sequence INTEGER NOT NULL, event BLOB NOT NULL, PRIMARY KEY(job_id, sequence)) WITHOUT ROWID;"
    "CREATE TABLE IF NOT EXISTS evaluations(cache_key TEXT PRIMARY KEY, model_version TEXT NOT NULL,"
    " case_json TEXT NOT NULL, outputs TEXT NOT NULL, output_values TEXT NOT NULL, created_unix_ms INTEGER NOT NULL,"
    " last_used_unix_ms INTEGER NOT NULL DEFAULT 0);"
    "CREATE INDEX IF NOT EXISTS evaluations_by_use ON evaluations(last_used_unix_ms);";

void setVersion(sqlite3* db, int version) {
  Stmt(db, "UPDATE meta SET value = ? WHERE key = 'schema_version'").bind(1, std::to_string(version)).step();
}

}  // namespace

JobStore::JobStore(const std::string& path, StoreOptions options) : lock_(path), path_(path), options_(options) {
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("job store: cannot open '" + path + "': " + m);
  }
  try {
    openSchema();
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

JobStore::~JobStore() { sqlite3_close(db_); }

void JobStore::openSchema() {
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);
  // Only takes effect on a new file (before its first table): deleted jobs then give their pages
  // back to the file system (applyRetention runs the incremental vacuum). A version-1 store
  // keeps reusing its free pages instead, which also bounds it.
  exec(db_, "PRAGMA auto_vacuum = INCREMENTAL");
  {
    Stmt wal(db_, "PRAGMA journal_mode=WAL");
    if (!wal.step() || wal.text(0) != "wal") throw std::runtime_error("job store: '" + path_ + "' cannot use WAL mode");
  }
  exec(db_, "PRAGMA synchronous=NORMAL");
  exec(db_, "PRAGMA foreign_keys=ON");
  exec(db_, kJournalSizeLimit);
  if (options_.max_pages > 0)
    exec(db_, ("PRAGMA max_page_count = " + std::to_string(options_.max_pages)).c_str());
  exec(db_, "CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  std::string version;
  {
    Stmt v(db_, "SELECT value FROM meta WHERE key = 'schema_version'");
    if (v.step()) version = v.text(0);
  }
  if (version.empty()) {  // a new store
    Transaction t(db_);
    exec(db_, kSchemaV3);
    exec(db_, kUsersTable);
    Stmt(db_, "INSERT INTO meta(key, value) VALUES('schema_version', ?)").bind(1, std::to_string(kSchemaVersion)).step();
    t.commit();
  } else if (version == "1") {
    migrateFrom1();
    migrateFrom2();
  } else if (version == "2") {
    migrateFrom2();
  } else if (version != std::to_string(kSchemaVersion)) {
    throw std::runtime_error("job store: '" + path_ + "' has schema version " + version + ", this server reads " +
                             std::to_string(kSchemaVersion) + " (and migrates 1 and 2)");
  }
  cache_count_ = sqlite::integerOf(db_, "SELECT count(*) FROM evaluations");
  use_clock_ = sqlite::integerOf(db_, "SELECT coalesce(max(last_used_unix_ms), 0) FROM evaluations");
  if (cache_count_ > options_.cache_entries) {  // a smaller --cache-entries than the last run's
    try {
      std::lock_guard lock(mutex_);
      evictCacheLocked();
    } catch (const std::exception& e) {
      noteDroppedWrite("evaluation cache eviction at start-up", e);
    }
  }
}

// Version 1 -> 2: the evaluation cache gains last_used_unix_ms (its entries used last when they
// were stored) and the index the eviction walks. One transaction: all or nothing.
void JobStore::migrateFrom1() {
  Transaction t(db_);
  exec(db_,
       "ALTER TABLE evaluations ADD COLUMN last_used_unix_ms INTEGER NOT NULL DEFAULT 0;"
       "UPDATE evaluations SET last_used_unix_ms = created_unix_ms;"
       "CREATE INDEX IF NOT EXISTS evaluations_by_use ON evaluations(last_used_unix_ms);");
  setVersion(db_, 2);
  t.commit();
  logLine({{"event", "store_migrated"}, {"store", path_}, {"from_version", 1}, {"to_version", 2}});
}

// Version 2 -> 3: jobs gain their owner ('' for the jobs already there: they were started before
// there were users), and the users table appears (empty: the server stays open until a user is
// added). One transaction.
void JobStore::migrateFrom2() {
  Transaction t(db_);
  exec(db_, "ALTER TABLE jobs ADD COLUMN owner TEXT NOT NULL DEFAULT '';");
  exec(db_, kUsersTable);
  setVersion(db_, 3);
  t.commit();
  logLine({{"event", "store_migrated"}, {"store", path_}, {"from_version", 2}, {"to_version", 3}});
}

}  // namespace wheelset::server
