// The job store's file: opened after its lock, set up (WAL, limits) and given the schema of
// version 2, or migrated to it from version 1 keeping every row (job_store.hpp has the schema).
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

constexpr const char* kSchemaV2 =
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
    " case_json TEXT NOT NULL, outputs TEXT NOT NULL, output_values TEXT NOT NULL, created_unix_ms INTEGER NOT NULL,"
    " last_used_unix_ms INTEGER NOT NULL DEFAULT 0);"
    "CREATE INDEX IF NOT EXISTS evaluations_by_use ON evaluations(last_used_unix_ms);";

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
    exec(db_, kSchemaV2);
    Stmt(db_, "INSERT INTO meta(key, value) VALUES('schema_version', ?)").bind(1, std::to_string(kSchemaVersion)).step();
    t.commit();
  } else if (version == "1") {
    migrateFrom1();
  } else if (version != std::to_string(kSchemaVersion)) {
    throw std::runtime_error("job store: '" + path_ + "' has schema version " + version + ", this server reads " +
                             std::to_string(kSchemaVersion) + " (and migrates 1)");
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
  exec(db_, kSchemaV2);  // anything else of version 2 not there yet (nothing today)
  Stmt(db_, "UPDATE meta SET value = ? WHERE key = 'schema_version'").bind(1, std::to_string(kSchemaVersion)).step();
  t.commit();
  logLine({{"event", "store_migrated"}, {"store", path_}, {"from_version", 1}, {"to_version", kSchemaVersion}});
}

}  // namespace wheelset::server
