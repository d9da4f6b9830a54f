#pragma once
// Jobs and results for the store tests (test_job_store.cpp, test_result_chunks.cpp,
// test_store_bounds.cpp, test_users.cpp): a queued forced-response job, a result of an exact
// serialised size, a job finished with one, the status code an RpcError carries, and a store as
// an older server wrote it.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <functional>
#include <string>

#include "job_store.hpp"
#include "rpc_error.hpp"

namespace wheelset::test {

inline wheelset::v1::Job queuedJob(const std::string& id) {
  wheelset::v1::Job j;
  j.set_job_id(id);
  j.set_kind(wheelset::v1::JOB_KIND_FORCED);
  j.set_state(wheelset::v1::JOB_STATE_QUEUED);
  j.mutable_request()->mutable_forced()->mutable_case_()->set_line_spacing_hz(0.5);
  j.mutable_request()->mutable_forced()->add_outputs("traction_force_rms_time_n");
  j.set_created_unix_ms(wheelset::server::nowUnixMs());
  j.set_model_version("test-model");
  return j;
}

/// A result of at least `bytes` serialised, at most 2 more (a resolved-case text filling it; no
/// maps, so its serialisation is one byte string). Not always exact: where a length's varint
/// grows by a byte the size skips a value.
inline wheelset::v1::JobResult resultOfSize(std::size_t bytes) {
  wheelset::v1::JobResult r;
  std::string* text = r.mutable_forced()->mutable_case_json();
  text->assign(bytes, 'c');
  text->resize(bytes - (r.ByteSizeLong() - bytes));  // less the tags and lengths around it
  while (r.ByteSizeLong() < bytes) text->push_back('c');
  EXPECT_LE(r.ByteSizeLong(), bytes + 2);
  return r;
}

/// Inserts `id` and runs it to SUCCEEDED with `result`.
inline void finishWithResult(wheelset::server::JobStore& store, const std::string& id,
                             const wheelset::v1::JobResult& result) {
  store.insert(queuedJob(id));
  ASSERT_TRUE(store.transition(id, {wheelset::v1::JOB_STATE_QUEUED}, wheelset::v1::JOB_STATE_RUNNING, "running"));
  ASSERT_TRUE(store.transition(id, {wheelset::v1::JOB_STATE_RUNNING}, wheelset::v1::JOB_STATE_SUCCEEDED, "succeeded",
                               nullptr, &result));
}

/// The same with a result of about `bytes` (resultOfSize); returns its exact size.
inline std::int64_t finishWithResult(wheelset::server::JobStore& store, const std::string& id, std::size_t bytes) {
  const wheelset::v1::JobResult r = resultOfSize(bytes);
  finishWithResult(store, id, r);
  return static_cast<std::int64_t>(r.ByteSizeLong());
}

/// The code of the RpcError `f` throws (OK when it throws none).
inline grpc::StatusCode codeOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const wheelset::server::RpcError& e) {
    return e.code();
  }
  return grpc::StatusCode::OK;
}

/// A store of schema `version` 1 or 2 as those servers wrote it (version 2: the cache's
/// last_used_unix_ms), holding one SUCCEEDED job 'job-old' with queuedJob's request.
inline void writeOldStore(const std::string& path, int version) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  const std::string schema =
      std::string("PRAGMA journal_mode=WAL;"
                  "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
                  "CREATE TABLE jobs(ordinal INTEGER PRIMARY KEY AUTOINCREMENT, job_id TEXT NOT NULL UNIQUE,"
                  " kind INTEGER NOT NULL, state INTEGER NOT NULL, request BLOB NOT NULL, result BLOB,"
                  " error_message TEXT NOT NULL DEFAULT '', created_unix_ms INTEGER NOT NULL,"
                  " started_unix_ms INTEGER NOT NULL DEFAULT 0, finished_unix_ms INTEGER NOT NULL DEFAULT 0,"
                  " last_sequence INTEGER NOT NULL DEFAULT 0, rerun_of TEXT NOT NULL DEFAULT '',"
                  " model_version TEXT NOT NULL);"
                  "CREATE INDEX jobs_by_state ON jobs(state, ordinal);"
                  "CREATE TABLE job_events(job_id TEXT NOT NULL REFERENCES jobs(job_id) ON DELETE CASCADE,"
                  " sequence INTEGER NOT NULL, event BLOB NOT NULL, PRIMARY KEY(job_id, sequence)) WITHOUT ROWID;"
                  "CREATE TABLE evaluations(cache_key TEXT PRIMARY KEY, model_version TEXT NOT NULL,"
                  " case_json TEXT NOT NULL, outputs TEXT NOT NULL, output_values TEXT NOT NULL,"
                  " created_unix_ms INTEGER NOT NULL") +
      (version >= 2 ? ", last_used_unix_ms INTEGER NOT NULL DEFAULT 0);" : ");") +
      "INSERT INTO meta VALUES('schema_version', '" + std::to_string(version) + "');";
  ASSERT_EQ(sqlite3_exec(db, schema.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  const std::string request = queuedJob("x").request().SerializeAsString();
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO jobs(job_id, kind, state, request, created_unix_ms, model_version) "
                         "VALUES('job-old', 3, 3, ?, 1000, 'm')", -1, &s, nullptr);
  sqlite3_bind_blob(s, 1, request.data(), static_cast<int>(request.size()), SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(s), SQLITE_DONE);
  sqlite3_finalize(s);
  sqlite3_close(db);
}

}  // namespace wheelset::test
