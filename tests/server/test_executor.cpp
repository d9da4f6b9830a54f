// The bounded executor (server/src/executor.hpp): at most `workers` tasks at once, at most
// `capacity` waiting, a full queue refuses (the service's RESOURCE_EXHAUSTED), force-submitted
// tasks (re-queued after a restart) pass the bound, a removed waiting task gives its place back,
// shutdown drops the waiting tasks.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "executor.hpp"

namespace ws = wheelset::server;

namespace {

// How long a test waits for the workers to pick tasks up (generous: a loaded 2-core machine).
constexpr auto kPickupTimeout = std::chrono::seconds(10);

// A gate the tasks wait at until the test opens it.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  std::atomic<int> entered{0};
  void wait() {
    ++entered;
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return open; });
  }
  void release() {
    {
      std::lock_guard lock(m);
      open = true;
    }
    cv.notify_all();
  }
  bool waitEntered(int n) {
    const auto until = std::chrono::steady_clock::now() + kPickupTimeout;
    while (entered < n && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return entered >= n;
  }
};

TEST(Executor, AFullQueueRefusesAndAcceptsAgainOnceItDrains) {
  Gate gate;
  std::atomic<int> done{0};
  ws::Executor ex(1, 2);
  auto task = [&] {
    gate.wait();
    ++done;
  };
  ASSERT_TRUE(ex.trySubmit(task));  // runs (blocked at the gate)
  ASSERT_TRUE(gate.waitEntered(1));
  EXPECT_TRUE(ex.trySubmit(task));  // waiting 1
  EXPECT_TRUE(ex.trySubmit(task));  // waiting 2 = capacity
  EXPECT_FALSE(ex.trySubmit(task)); // full: refused, not kept
  EXPECT_EQ(ex.queued(), 2u);
  EXPECT_EQ(ex.running(), 1u);
  EXPECT_TRUE(ex.forceSubmit(task));  // already accepted work passes the bound
  EXPECT_EQ(ex.queued(), 3u);
  gate.release();
  const auto until = std::chrono::steady_clock::now() + kPickupTimeout;
  while (done < 4 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(done, 4);
  EXPECT_TRUE(ex.trySubmit([] {}));
}

TEST(Executor, ACapacityOfZeroRunsOnIdleWorkersAndRefusesOnlyWhenAllAreBusy) {
  Gate gate;
  ws::Executor ex(2, 0);
  ASSERT_TRUE(ex.trySubmit([&] { gate.wait(); }));  // an idle worker takes it
  ASSERT_TRUE(ex.trySubmit([&] { gate.wait(); }));  // and the other idle worker this one
  ASSERT_TRUE(gate.waitEntered(2));
  EXPECT_FALSE(ex.trySubmit([] {}));  // both busy, nothing may wait
  gate.release();
}

TEST(Executor, ARemovedWaitingTaskGivesItsPlaceBackAndNeverRuns) {
  Gate gate;
  std::atomic<int> removed_ran{0};
  ws::Executor ex(1, 1);
  ASSERT_TRUE(ex.trySubmit([&] { gate.wait(); }, "running"));
  ASSERT_TRUE(gate.waitEntered(1));
  ASSERT_TRUE(ex.trySubmit([&] { ++removed_ran; }, "a"));
  EXPECT_FALSE(ex.trySubmit([] {}, "b"));  // full
  EXPECT_FALSE(ex.remove("running"));      // taken by a worker already: not waiting
  EXPECT_FALSE(ex.remove(""));             // no key, nothing removable
  EXPECT_TRUE(ex.remove("a"));
  EXPECT_FALSE(ex.remove("a"));
  EXPECT_EQ(ex.queued(), 0u);
  EXPECT_TRUE(ex.trySubmit([] {}, "b"));   // the place is free again
  gate.release();
  ex.shutdown();
  EXPECT_EQ(removed_ran, 0);
}

TEST(Executor, RunsAtMostWorkersTasksAtOnce) {
  Gate gate;
  std::atomic<int> now{0}, peak{0};
  ws::Executor ex(2, 10);
  for (int i = 0; i < 6; ++i)
    ASSERT_TRUE(ex.trySubmit([&] {
      const int n = ++now;
      int p = peak;
      while (n > p && !peak.compare_exchange_weak(p, n)) {
      }
      gate.wait();
      --now;
    }));
  ASSERT_TRUE(gate.waitEntered(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(gate.entered, 2);  // the other four wait for a worker
  gate.release();
  ex.shutdown();  // waits for the running ones; may drop waiting ones
  EXPECT_LE(peak, 2);
}

TEST(Executor, ShutdownDropsWaitingTasksAndRefusesNewOnes) {
  Gate gate;
  std::atomic<int> done{0};
  ws::Executor ex(1, 5);
  ASSERT_TRUE(ex.trySubmit([&] {
    gate.wait();
    ++done;
  }));
  ASSERT_TRUE(gate.waitEntered(1));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(ex.trySubmit([&] { ++done; }));
  std::thread releaser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    gate.release();
  });
  EXPECT_EQ(ex.shutdown(), 3u);  // the three waiting ones
  releaser.join();
  EXPECT_EQ(done, 1);            // the running one finished
  EXPECT_FALSE(ex.trySubmit([] {}));
  EXPECT_FALSE(ex.forceSubmit([] {}));
}

TEST(Executor, ATaskThatThrowsDoesNotTakeAWorkerDown) {
  ws::Executor ex(1, 4);
  std::atomic<bool> ran{false};
  ASSERT_TRUE(ex.trySubmit([] { throw std::runtime_error("boom"); }));
  ASSERT_TRUE(ex.trySubmit([&] { ran = true; }));
  const auto until = std::chrono::steady_clock::now() + kPickupTimeout;
  while (!ran && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(ran);
}

}  // namespace
