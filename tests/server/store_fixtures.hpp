#pragma once
// Jobs and results for the store tests (test_job_store.cpp, test_result_chunks.cpp,
// test_store_bounds.cpp): a queued forced-response job, a result of an exact serialised size,
// a job finished with one, and the status code an RpcError carries.

#include <gtest/gtest.h>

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

}  // namespace wheelset::test
