#include "sqlite_statement.hpp"

namespace wheelset::server::sqlite {

void fail(sqlite3* db, int rc, const std::string& what) {
  const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
  const std::string store = std::string("job store '") + (file && *file ? file : "?") + "'";
  const std::string message = store + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)) + (what.empty() ? "" : " (" + what + ")");
  if ((rc & 0xff) == SQLITE_FULL) throw StoreFullError(message);
  throw std::runtime_error(message);
}

void exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string m = err ? err : "";
    sqlite3_free(err);
    fail(db, rc, m.empty() ? sql : std::string(sql).substr(0, 40));
  }
}

Stmt::Stmt(sqlite3* db, const char* sql) : db_(db) {
  const int rc = sqlite3_prepare_v2(db, sql, -1, &s_, nullptr);
  if (rc != SQLITE_OK) fail(db, rc, std::string("in: ") + sql);
}

void Stmt::check(int rc) {
  if (rc != SQLITE_OK) fail(db_, rc, "binding a value");
}

Stmt& Stmt::bind(int i, const std::string& v) {
  check(sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  return *this;
}

Stmt& Stmt::blob(int i, const std::string& v) {
  // SQLITE_TOOBIG beyond the 1e9-byte blob limit (SQLITE_MAX_LENGTH): a failed bind, not a crash.
  check(sqlite3_bind_blob64(s_, i, v.data(), static_cast<sqlite3_uint64>(v.size()), SQLITE_TRANSIENT));
  return *this;
}

Stmt& Stmt::bind(int i, std::int64_t v) {
  check(sqlite3_bind_int64(s_, i, v));
  return *this;
}

Stmt& Stmt::null(int i) {
  check(sqlite3_bind_null(s_, i));
  return *this;
}

Stmt& Stmt::bind(const char* name, std::int64_t v) {
  const int i = sqlite3_bind_parameter_index(s_, name);
  if (i > 0) bind(i, v);
  return *this;
}

Stmt& Stmt::bind(const char* name, const std::string& v) {
  const int i = sqlite3_bind_parameter_index(s_, name);
  if (i > 0) bind(i, v);
  return *this;
}

bool Stmt::step() {
  const int rc = sqlite3_step(s_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, rc, "");
}

std::string Stmt::text(int col) {
  const void* p = sqlite3_column_blob(s_, col);
  const int n = sqlite3_column_bytes(s_, col);
  return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string();
}

std::int64_t integerOf(sqlite3* db, const char* sql) {
  Stmt q(db, sql);
  return q.step() ? q.integer(0) : 0;
}

}  // namespace wheelset::server::sqlite
