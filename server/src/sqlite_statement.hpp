#pragma once
// Small RAII helpers over SQLite's C API for the job store (job_store.cpp, store_schema.cpp,
// store_maintenance.cpp): a prepared statement, a write transaction, and the one place that
// turns a result code into an exception (a full store or disk becoming StoreFullError).

#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "job_store.hpp"

namespace wheelset::server::sqlite {

/// Throws for a failed call: StoreFullError for SQLITE_FULL (disk full, or the page limit of
/// --store-max-pages reached), std::runtime_error otherwise; the message names the store.
[[noreturn]] void fail(sqlite3* db, int rc, const std::string& what);

/// Runs SQL without results (several statements allowed).
void exec(sqlite3* db, const char* sql);

// A prepared statement, finalised on scope exit.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql);
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, const std::string& v);
  Stmt& blob(int i, const std::string& v);
  Stmt& bind(int i, std::int64_t v);
  Stmt& null(int i);
  /// Bind a named parameter (":name"), if the statement has it.
  Stmt& bind(const char* name, std::int64_t v);
  Stmt& bind(const char* name, const std::string& v);
  /// true: a row is available; false: done.
  bool step();
  std::int64_t integer(int col) { return sqlite3_column_int64(s_, col); }
  std::string text(int col);
  bool isNull(int col) { return sqlite3_column_type(s_, col) == SQLITE_NULL; }
  sqlite3_stmt* get() { return s_; }

 private:
  void check(int rc);
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { exec(db_, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

/// A single integer from a query without parameters (a PRAGMA, a count).
std::int64_t integerOf(sqlite3* db, const char* sql);

}  // namespace wheelset::server::sqlite
