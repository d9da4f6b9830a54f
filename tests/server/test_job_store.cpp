// The job store (server/src/job_store.hpp): jobs, their requests, events and results survive a
// reopen (a restart), running jobs become INTERRUPTED at start-up, queued ones are found again,
// transitions are guarded by the state, pages (bounded with payloads), large results left out
// of a get, deletion and the evaluation cache.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "job_store.hpp"
#include "result_chunks.hpp"
#include "rpc_error.hpp"
#include "store_fixtures.hpp"
#include "temp_store.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;
using wheelset::test::codeOf;
using wheelset::test::finishWithResult;

namespace {

class JobStoreTest : public ::testing::Test {
 protected:
  static v1::Job newJob(const std::string& id) { return wheelset::test::queuedJob(id); }
  wheelset::test::TempStorePath temp_{"wheelset_store"};
  const std::string& path_ = temp_.path();
};

TEST_F(JobStoreTest, JobsRequestsEventsAndResultsSurviveAReopen) {
  {
    ws::JobStore store(path_);
    const v1::Job inserted = store.insert(newJob("job-a"));
    EXPECT_EQ(inserted.last_sequence(), 1);  // "accepted"
    ASSERT_TRUE(store.transition("job-a", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_RUNNING, "running"));
    v1::JobEvent e;
    e.set_iteration(3);
    e.set_objective(579.5);
    (*e.mutable_best_point())["guidance_stiffness_n_m"] = 5e6;
    EXPECT_EQ(store.appendEvent("job-a", e).sequence(), 3);
    v1::JobResult r;
    (*r.mutable_forced()->mutable_values())["traction_force_rms_time_n"] = 1234.5;
    ASSERT_TRUE(store.transition("job-a", {v1::JOB_STATE_RUNNING}, v1::JOB_STATE_SUCCEEDED, "succeeded", nullptr, &r));
  }
  ws::JobStore store(path_);  // the "restart"
  const auto j = store.get("job-a");
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ(j->state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(j->kind(), v1::JOB_KIND_FORCED);
  EXPECT_EQ(j->request().forced().case_().line_spacing_hz(), 0.5);
  EXPECT_EQ(j->result().forced().values().at("traction_force_rms_time_n"), 1234.5);
  EXPECT_EQ(j->last_sequence(), 4);
  EXPECT_GT(j->started_unix_ms(), 0);
  EXPECT_GE(j->finished_unix_ms(), j->started_unix_ms());
  const auto events = store.events("job-a", 0);
  ASSERT_EQ(events.size(), 4u);
  for (std::size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i].sequence(), static_cast<std::int64_t>(i + 1));
  EXPECT_EQ(events[0].state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(events[2].iteration(), 3);
  EXPECT_EQ(events[2].state(), v1::JOB_STATE_RUNNING);  // a progress event carries the current state
  EXPECT_EQ(events[2].best_point().at("guidance_stiffness_n_m"), 5e6);
  EXPECT_EQ(events[3].state(), v1::JOB_STATE_SUCCEEDED);
  // Resuming after a sequence number gives the rest only.
  const auto rest = store.events("job-a", 2);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest.front().sequence(), 3);
}

TEST_F(JobStoreTest, RunningJobsBecomeInterruptedAtStartupAndQueuedOnesAreFoundAgain) {
  {
    ws::JobStore store(path_);
    store.insert(newJob("job-running"));
    store.insert(newJob("job-queued"));
    store.insert(newJob("job-done"));
    ASSERT_TRUE(store.transition("job-running", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_RUNNING, "running"));
    ASSERT_TRUE(store.transition("job-done", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_CANCELLED, "cancelled"));
  }  // the process "dies" with job-running running
  ws::JobStore store(path_);
  const auto interrupted = store.interruptRunning("the server stopped");
  ASSERT_EQ(interrupted.size(), 1u);
  EXPECT_EQ(interrupted[0], "job-running");
  const auto j = store.get("job-running");
  EXPECT_EQ(j->state(), v1::JOB_STATE_INTERRUPTED);
  EXPECT_EQ(j->error_message(), "the server stopped");
  EXPECT_TRUE(ws::isTerminal(j->state()));
  EXPECT_EQ(store.events("job-running", 0).back().state(), v1::JOB_STATE_INTERRUPTED);
  // Its request is intact, so it can be re-run.
  EXPECT_EQ(j->request().forced().outputs(0), "traction_force_rms_time_n");
  const auto queued = store.queuedJobs();
  ASSERT_EQ(queued.size(), 1u);
  EXPECT_EQ(queued[0], "job-queued");
  EXPECT_EQ(store.get("job-done")->state(), v1::JOB_STATE_CANCELLED);
  EXPECT_TRUE(store.interruptRunning("again").empty());  // idempotent
}

TEST_F(JobStoreTest, TransitionsAreGuardedByTheCurrentState) {
  ws::JobStore store(path_);
  store.insert(newJob("job-a"));
  EXPECT_FALSE(store.transition("job-a", {v1::JOB_STATE_RUNNING}, v1::JOB_STATE_SUCCEEDED, "no"));
  EXPECT_EQ(store.get("job-a")->state(), v1::JOB_STATE_QUEUED);
  EXPECT_EQ(store.get("job-a")->last_sequence(), 1);  // nothing appended by a refused transition
  EXPECT_TRUE(store.transition("job-a", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_CANCELLED, "yes"));
  EXPECT_FALSE(store.get("job-b").has_value());
}

TEST_F(JobStoreTest, ListsNewestFirstByStateInPages) {
  ws::JobStore store(path_);
  for (int i = 0; i < 5; ++i) store.insert(newJob("job-" + std::to_string(i)));
  ASSERT_TRUE(store.transition("job-1", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_CANCELLED, "c"));
  auto p1 = store.list(v1::JOB_STATE_UNSPECIFIED, 2, "", false);
  ASSERT_EQ(p1.jobs.size(), 2u);
  EXPECT_EQ(p1.jobs[0].job_id(), "job-4");
  EXPECT_EQ(p1.jobs[1].job_id(), "job-3");
  EXPECT_FALSE(p1.jobs[0].has_request());  // summary
  auto p2 = store.list(v1::JOB_STATE_UNSPECIFIED, 2, p1.next_page_token, true);
  ASSERT_EQ(p2.jobs.size(), 2u);
  EXPECT_EQ(p2.jobs[0].job_id(), "job-2");
  EXPECT_TRUE(p2.jobs[0].has_request());
  auto p3 = store.list(v1::JOB_STATE_UNSPECIFIED, 2, p2.next_page_token, false);
  ASSERT_EQ(p3.jobs.size(), 1u);
  EXPECT_TRUE(p3.next_page_token.empty());
  auto cancelled = store.list(v1::JOB_STATE_CANCELLED, 50, "", false);
  ASSERT_EQ(cancelled.jobs.size(), 1u);
  EXPECT_EQ(cancelled.jobs[0].job_id(), "job-1");
}

TEST_F(JobStoreTest, ListsByKindAndOwnerAcrossPages) {
  ws::JobStore store(path_);
  // job-0 .. job-5: kinds study, optimisation, study, ...; owners ann, bob, ann, bob, ...
  for (int i = 0; i < 6; ++i) {
    v1::Job j = newJob("job-" + std::to_string(i));
    j.set_kind(i % 2 == 0 ? v1::JOB_KIND_STUDY : v1::JOB_KIND_OPTIMISATION);
    j.set_owner(i % 3 == 0 ? "ann" : "bob");
    store.insert(j);
  }
  const auto ids = [](const ws::JobStore::Page& p) {
    std::vector<std::string> out;
    for (const auto& j : p.jobs) out.push_back(j.job_id());
    return out;
  };
  ws::JobStore::ListFilter studies;
  studies.kind = v1::JOB_KIND_STUDY;
  EXPECT_EQ(ids(store.list(studies, 50, "", false)), (std::vector<std::string>{"job-4", "job-2", "job-0"}));
  // One a page: the next page's token continues the filtered listing, not the whole one.
  auto p1 = store.list(studies, 1, "", false);
  auto p2 = store.list(studies, 1, p1.next_page_token, false);
  auto p3 = store.list(studies, 1, p2.next_page_token, false);
  EXPECT_EQ(ids(p1).at(0) + ids(p2).at(0) + ids(p3).at(0), "job-4job-2job-0");
  EXPECT_TRUE(p3.next_page_token.empty());
  ws::JobStore::ListFilter anns;
  anns.owner = "ann";
  EXPECT_EQ(ids(store.list(anns, 50, "", false)), (std::vector<std::string>{"job-3", "job-0"}));
  anns.kind = v1::JOB_KIND_STUDY;
  EXPECT_EQ(ids(store.list(anns, 50, "", false)), (std::vector<std::string>{"job-0"}));
  anns.state = v1::JOB_STATE_RUNNING;
  EXPECT_TRUE(store.list(anns, 50, "", false).jobs.empty());
  ws::JobStore::ListFilter nobody;
  nobody.owner = "nobody";
  EXPECT_TRUE(store.list(nobody, 50, "", false).jobs.empty());
}

TEST_F(JobStoreTest, EvaluationCacheIsKeyedByModelCaseAndOutputsAndSurvivesAReopen) {
  {
    ws::JobStore store(path_);
    store.storeValues("m1", R"({"seed":1})", "a,b", {{"a", 1.0 / 3.0}, {"b", -2.5e-300}});
  }
  ws::JobStore store(path_);
  const auto hit = store.cachedValues("m1", R"({"seed":1})", "a,b");
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->at("a"), 1.0 / 3.0);  // 17 digits: exact
  EXPECT_EQ(hit->at("b"), -2.5e-300);
  EXPECT_FALSE(store.cachedValues("m2", R"({"seed":1})", "a,b").has_value());  // another model version
  EXPECT_FALSE(store.cachedValues("m1", R"({"seed":2})", "a,b").has_value());  // another case
  EXPECT_FALSE(store.cachedValues("m1", R"({"seed":1})", "a").has_value());    // other outputs
  EXPECT_NE(ws::JobStore::cacheKey("m1", "ab", "c"), ws::JobStore::cacheKey("m1", "a", "bc"));
}

TEST_F(JobStoreTest, AResultOverTheInlineLimitIsLeftOutOfGetWithItsSizeSet) {
  ws::JobStore store(path_);
  const std::int64_t large = finishWithResult(store, "job-large", ws::kMaxInlineResultBytes + 1);
  const std::int64_t small = finishWithResult(store, "job-small", 1000);
  ASSERT_GT(large, ws::kMaxInlineResultBytes);
  const auto l = store.get("job-large");
  EXPECT_FALSE(l->has_result());  // GetJob stays small: the client streams it (GetJobResult)
  EXPECT_EQ(l->result_bytes(), large);
  EXPECT_TRUE(l->has_request());
  const auto s = store.get("job-small");
  EXPECT_EQ(static_cast<std::int64_t>(s->result().ByteSizeLong()), small);
  EXPECT_EQ(s->result_bytes(), small);
  EXPECT_EQ(store.get("job-small", false)->result_bytes(), small);  // a summary too
  store.insert(newJob("job-queued"));
  EXPECT_EQ(store.get("job-queued")->result_bytes(), 0);  // no result
}

TEST_F(JobStoreTest, APageWithPayloadsStaysWithinItsByteBudget) {
  ws::JobStore store(path_);
  // Three results that are each inline-sized, but only two fit one page's payload budget.
  std::int64_t each = 0;
  for (const char* id : {"job-0", "job-1", "job-2"}) each = finishWithResult(store, id, ws::kMaxPagePayloadBytes * 3 / 8);
  ASSERT_LE(each, ws::kMaxInlineResultBytes);
  const auto p1 = store.list(v1::JOB_STATE_UNSPECIFIED, 50, "", true);
  ASSERT_EQ(p1.jobs.size(), 2u);  // the page ends early, before the job that would exceed it
  EXPECT_EQ(p1.jobs[0].job_id(), "job-2");
  EXPECT_TRUE(p1.jobs[0].has_result() && p1.jobs[1].has_result() && p1.jobs[1].has_request());
  ASSERT_FALSE(p1.next_page_token.empty());
  const auto p2 = store.list(v1::JOB_STATE_UNSPECIFIED, 50, p1.next_page_token, true);
  ASSERT_EQ(p2.jobs.size(), 1u);
  EXPECT_EQ(p2.jobs[0].job_id(), "job-0");
  EXPECT_TRUE(p2.jobs[0].has_result());
  EXPECT_TRUE(p2.next_page_token.empty());
  const auto summaries = store.list(v1::JOB_STATE_UNSPECIFIED, 50, "", false);  // no budget needed
  ASSERT_EQ(summaries.jobs.size(), 3u);
  for (const auto& j : summaries.jobs) {
    EXPECT_FALSE(j.has_request() || j.has_result());
    EXPECT_EQ(j.result_bytes(), each);
  }
}

TEST_F(JobStoreTest, DeleteRemovesAFinishedJobWithItsEventsAndRefusesUnfinishedOnes) {
  ws::JobStore store(path_);
  finishWithResult(store, "job-done", 1000);
  store.insert(newJob("job-other"));
  store.insert(newJob("job-running"));
  ASSERT_TRUE(store.transition("job-running", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_RUNNING, "running"));
  const auto d = store.remove("job-done");
  EXPECT_EQ(d.job.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_FALSE(d.job.has_result());
  EXPECT_EQ(d.events, 3);  // accepted, running, succeeded
  EXPECT_FALSE(store.get("job-done").has_value());
  EXPECT_TRUE(store.events("job-done", 0).empty());
  EXPECT_EQ(store.events("job-other", 0).size(), 1u);  // another job's events untouched
  EXPECT_EQ(codeOf([&] { store.remove("job-done"); }), grpc::StatusCode::NOT_FOUND);
  for (const char* id : {"job-other", "job-running"}) {
    try {
      store.remove(id);
      ADD_FAILURE() << id << " was deleted unfinished";
    } catch (const ws::RpcError& e) {
      EXPECT_EQ(e.code(), grpc::StatusCode::FAILED_PRECONDITION);
      const std::string state = id == std::string("job-other") ? "JOB_STATE_QUEUED" : "JOB_STATE_RUNNING";
      EXPECT_NE(std::string(e.what()).find(state), std::string::npos) << e.what();  // names the state
    }
    EXPECT_TRUE(store.get(id).has_value());
  }
}

}  // namespace
