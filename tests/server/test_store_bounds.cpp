// The job store's bounds and its owner (server/src/store_maintenance.cpp, store_cache.cpp,
// store_schema.cpp, store_lock.cpp, and the job manager's side of a full store): finished jobs
// deleted by age and, oldest first, by size, the space given back; the evaluation cache evicting
// the least recently used; a version-1 store migrated with its rows; a second owner refused
// while the first holds the lock, and the lock freed when its holder is killed; a full store
// refusing new jobs, dropping cache writes, keeping every job's last state, and a job whose
// result does not fit recorded FAILED.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "job_manager.hpp"
#include "job_store.hpp"
#include "log.hpp"
#include "result_chunks.hpp"
#include "store_fixtures.hpp"
#include "store_lock.hpp"
#include "temp_store.hpp"

namespace ws = wheelset::server;
namespace v1 = wheelset::v1;
using wheelset::test::codeOf;
using wheelset::test::finishWithResult;
using wheelset::test::queuedJob;

namespace {

constexpr std::int64_t kDayMs = ws::StoreOptions::kDayMs;
constexpr std::int64_t kPageBytes = 4096;  // SQLite's default page size, which the store keeps

class StoreBoundsTest : public ::testing::Test {
 protected:
  void SetUp() override { ws::setLogEnabled(false); }
  void TearDown() override { ws::setLogEnabled(true); }
  // Pages of the store file as SQLite counts them (the WAL's included), read beside the store.
  std::int64_t pageCount() {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(path_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, "PRAGMA page_count", -1, &s, nullptr);
    const std::int64_t n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
    sqlite3_finalize(s);
    sqlite3_close(db);
    return n;
  }
  wheelset::test::TempStorePath temp_{"wheelset_bounds"};
  const std::string& path_ = temp_.path();
};

TEST_F(StoreBoundsTest, FinishedJobsOlderThanTheRetentionPeriodAreDeletedUnfinishedOnesNever) {
  ws::JobStore store(path_);  // the default 30 days
  finishWithResult(store, "job-done", 1000);
  store.insert(queuedJob("job-queued"));
  store.insert(queuedJob("job-running"));
  ASSERT_TRUE(store.transition("job-running", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_RUNNING, "running"));
  const std::int64_t now = ws::nowUnixMs();
  EXPECT_TRUE(store.applyRetention(now + 29 * kDayMs).deleted_by_age.empty());
  const auto r = store.applyRetention(now + 31 * kDayMs);
  EXPECT_EQ(r.deleted_by_age, std::vector<std::string>{"job-done"});
  EXPECT_TRUE(r.deleted_by_size.empty());
  EXPECT_FALSE(store.get("job-done").has_value());
  EXPECT_TRUE(store.events("job-done", 0).empty());
  EXPECT_TRUE(store.get("job-queued").has_value() && store.get("job-running").has_value());
}

TEST_F(StoreBoundsTest, OverTheSizeBoundTheOldestFinishedJobsGoFirstAndTheFileShrinks) {
  ws::StoreOptions o;
  o.max_store_bytes = 2 * ws::StoreOptions::kMiB;
  ws::JobStore store(path_, o);
  const std::vector<std::string> ids = {"job-0", "job-1", "job-2", "job-3"};  // finished in this order
  for (const auto& id : ids) {
    finishWithResult(store, id, 700 * 1024);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // distinct finish times
  }
  const std::int64_t before = store.sizeBytes();
  ASSERT_GT(before, o.max_store_bytes);
  // Just finished: kept for their clients (the grace), even over the bound.
  const auto kept = store.applyRetention(ws::nowUnixMs());
  EXPECT_TRUE(kept.deleted_by_size.empty());
  EXPECT_TRUE(kept.over_bound);
  const std::int64_t file_before = static_cast<std::int64_t>(std::filesystem::file_size(path_));  // checkpointed
  ASSERT_GT(file_before, o.max_store_bytes);
  const auto r = store.applyRetention(ws::nowUnixMs() + ws::JobStore::kSizeEvictionGraceMs + 1000);
  ASSERT_FALSE(r.deleted_by_size.empty());
  ASSERT_LT(r.deleted_by_size.size(), ids.size());
  EXPECT_TRUE(std::equal(r.deleted_by_size.begin(), r.deleted_by_size.end(), ids.begin()));  // oldest first
  EXPECT_FALSE(r.over_bound);
  EXPECT_LE(r.store_bytes, o.max_store_bytes);
  EXPECT_TRUE(store.get(ids.back()).has_value());
  // Incremental auto-vacuum: the deleted results' pages went back to the file system.
  EXPECT_LT(static_cast<std::int64_t>(std::filesystem::file_size(path_)), file_before);
}

TEST_F(StoreBoundsTest, TheCacheEvictsTheLeastRecentlyUsedBeyondItsBound) {
  ws::StoreOptions o;
  o.cache_entries = 3;
  ws::JobStore store(path_, o);
  const auto put = [&](const std::string& c) { store.storeValues("m", c, "x", {{"x", 1.0}}); };
  const auto has = [&](const std::string& c) { return store.cachedValues("m", c, "x").has_value(); };
  put("a");
  put("b");
  put("c");
  put("c");  // stored again: still one entry
  EXPECT_EQ(store.cacheEntries(), 3);
  ASSERT_TRUE(has("a"));  // used: now the most recent
  put("d");               // evicts b, the least recently used
  EXPECT_EQ(store.cacheEntries(), 3);
  EXPECT_FALSE(store.cachedValues("m", "b", "x").has_value());
  EXPECT_TRUE(has("c"));  // c, a, d remain; c used last
  put("e");               // evicts a
  EXPECT_FALSE(store.cachedValues("m", "a", "x").has_value());
  EXPECT_TRUE(has("c") && has("d") && has("e"));
}

TEST_F(StoreBoundsTest, AVersionOneStoreIsMigratedKeepingItsJobsAndCacheEntries) {
  wheelset::test::writeOldStore(path_, 1);
  {  // with two cache entries
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
    for (const auto& [c, created] : {std::pair<std::string, int>{"older", 1000}, {"newer", 2000}}) {
      const std::string sql = "INSERT INTO evaluations VALUES('" + ws::JobStore::cacheKey("m", c, "x") + "', 'm', '" +
                              c + "', 'x', 'x=2.5\n', " + std::to_string(created) + ")";
      ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    }
    sqlite3_close(db);
  }
  ws::StoreOptions o;
  o.cache_entries = 1;  // the migrated entries ordered by when they were stored: the older goes
  {
    ws::JobStore store(path_, o);
    const auto job = store.get("job-old");
    ASSERT_TRUE(job.has_value());
    EXPECT_EQ(job->state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(job->owner(), "");  // through version 2 to 3
    EXPECT_EQ(job->request().forced().outputs(0), "traction_force_rms_time_n");
    EXPECT_EQ(store.cacheEntries(), 1);
    EXPECT_EQ(store.cachedValues("m", "newer", "x")->at("x"), 2.5);
    EXPECT_FALSE(store.cachedValues("m", "older", "x").has_value());
  }
  ws::JobStore again(path_, o);  // the current version now: opened as it is
  EXPECT_TRUE(again.get("job-old").has_value());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &s, nullptr);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, 0))), std::to_string(ws::JobStore::kSchemaVersion));
  sqlite3_finalize(s);
  sqlite3_close(db);
}

TEST_F(StoreBoundsTest, ASecondOwnerIsRefusedNamingTheHolderAndTheLockDiesWithItsHolder) {
  {
    ws::JobStore first(path_);
    try {
      ws::JobStore second(path_);
      ADD_FAILURE() << "two owners of one store";
    } catch (const ws::StoreLockedError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("pid " + std::to_string(::getpid())), std::string::npos) << m;
      EXPECT_NE(m.find(ws::StoreLock::lockPath(path_)), std::string::npos) << m;
    }
  }
  EXPECT_NO_THROW(ws::JobStore{path_});  // released with its owner
  // A holder killed with SIGKILL: the kernel drops its lock.
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ws::StoreLock held(path_);
    (void)!::write(ready[1], "x", 1);
    ::pause();
    ::_exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  try {
    ws::StoreLock refused(path_);
    ADD_FAILURE() << "the child's lock was not seen";
  } catch (const ws::StoreLockedError& e) {
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(child)), std::string::npos) << e.what();
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ::close(ready[0]);
  ::close(ready[1]);
  EXPECT_NO_THROW(ws::StoreLock{path_});
}

TEST_F(StoreBoundsTest, AFullStoreRefusesNewJobsKeepsEveryStateAndDropsCacheWrites) {
  {
    ws::JobStore store(path_);
    store.insert(queuedJob("job-a"));
    ASSERT_TRUE(store.transition("job-a", {v1::JOB_STATE_QUEUED}, v1::JOB_STATE_RUNNING, "running"));
  }
  // The test hook: a few pages of room, far under what a job needs.
  constexpr std::int64_t kRoomPages = 8;
  ws::StoreOptions o;
  o.max_pages = pageCount() + kRoomPages;
  ws::JobStore store(path_, o);
  EXPECT_LT(store.roomBytes(), ws::JobStore::kMinRoomForJobBytes);
  try {
    store.insert(queuedJob("job-b"));
    ADD_FAILURE() << "a job accepted into a full store";
  } catch (const ws::RpcError& e) {
    EXPECT_EQ(e.code(), grpc::StatusCode::UNAVAILABLE);
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();  // names the store
    EXPECT_NE(std::string(e.what()).find("room"), std::string::npos) << e.what();  // and why
  }
  EXPECT_FALSE(store.get("job-b").has_value());
  // The outcome with a result larger than the room fails, changing nothing ...
  const v1::JobResult big = wheelset::test::resultOfSize(static_cast<std::size_t>((kRoomPages + 4) * kPageBytes));
  const std::int64_t sequence = store.get("job-a")->last_sequence();
  EXPECT_THROW(store.transition("job-a", {v1::JOB_STATE_RUNNING}, v1::JOB_STATE_SUCCEEDED, "succeeded", nullptr, &big),
               ws::StoreFullError);
  EXPECT_EQ(store.get("job-a")->state(), v1::JOB_STATE_RUNNING);
  EXPECT_EQ(store.get("job-a")->last_sequence(), sequence);
  // ... and FAILED without it fits.
  const std::string why = "the result did not fit";
  ASSERT_TRUE(store.transition("job-a", {v1::JOB_STATE_RUNNING}, v1::JOB_STATE_FAILED, why, &why));
  EXPECT_EQ(store.get("job-a")->state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(store.events("job-a", 0).back().state(), v1::JOB_STATE_FAILED);
  // Cache writes past the room are dropped, never thrown; progress events likewise.
  constexpr int kEntries = 100;  // 100 entries of 1 kB: far over 8 pages
  for (int i = 0; i < kEntries; ++i)
    EXPECT_NO_THROW(store.storeValues("m", std::string(1000, 'c') + std::to_string(i), "x", {{"x", 1.0}}));
  EXPECT_LT(store.cacheEntries(), kEntries);
  bool dropped = false;
  for (int i = 0; i < kEntries && !dropped; ++i) {
    v1::JobEvent e;
    e.set_message(std::string(1000, 'e'));
    dropped = store.appendEvent("job-a", e).sequence() == 0;
  }
  EXPECT_TRUE(dropped);
  EXPECT_EQ(store.get("job-a")->last_sequence(), store.events("job-a", 0).back().sequence());
  EXPECT_EQ(store.get("job-a")->state(), v1::JOB_STATE_FAILED);
}

TEST_F(StoreBoundsTest, AJobWhoseResultDoesNotFitTheStoreIsRecordedFailedWithTheReason) {
  { ws::JobStore create(path_); }
  // Room for the job (over kMinRoomForJobBytes) but not for its ~7.7 MB result: 32 s of time
  // histories at 4 kHz (6 columns) and the spectra of a 32 s record.
  constexpr std::int64_t kRoomBytes = ws::JobStore::kMinRoomForJobBytes + 1024 * 1024;
  ws::StoreOptions o;
  o.max_pages = pageCount() + kRoomBytes / kPageBytes;
  ws::JobStore store(path_, o);
  ws::JobManager jobs(store, ws::JobManagerOptions{1, 2, 1, ""});
  v1::JobRequest request;
  auto* a = request.mutable_analysis();
  a->set_analysis("forced");
  a->mutable_request()->mutable_case_()->set_duration_s(36);
  a->mutable_request()->mutable_case_()->set_pads(v1::PADS_ELASTIC);
  (*a->mutable_request()->mutable_options())["method"] = "time";
  (*a->mutable_request()->mutable_options())["history"] = "32";
  const v1::Job started = jobs.start(request, "");
  std::int64_t after = 0;
  bool finished = false;
  for (int polls = 0; !finished && polls < 600; ++polls)
    for (const auto& e : jobs.waitEvents(started.job_id(), after, std::chrono::milliseconds(100), &finished))
      after = e.sequence();
  ASSERT_TRUE(finished);
  const v1::Job j = jobs.get(started.job_id());
  EXPECT_EQ(j.state(), v1::JOB_STATE_FAILED);
  EXPECT_NE(j.error_message().find("could not be stored"), std::string::npos) << j.error_message();
  EXPECT_NE(j.error_message().find("full"), std::string::npos) << j.error_message();
  EXPECT_FALSE(j.has_result());
  EXPECT_EQ(j.result_bytes(), 0);
  EXPECT_EQ(store.events(started.job_id(), 0).back().state(), v1::JOB_STATE_FAILED);
  EXPECT_EQ(codeOf([&] { jobs.get(started.job_id(), false); }), grpc::StatusCode::OK);  // still answering
}

}  // namespace
