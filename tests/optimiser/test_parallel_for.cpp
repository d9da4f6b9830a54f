// Parallel evaluation: every slot filled once, errors isolated per task, results independent
// of the thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <new>
#include <stdexcept>

#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

TEST(ParallelFor, FillsEverySlotOnceAndIsolatesErrors) {
  constexpr std::size_t kTasks = 101;
  std::vector<int> calls(kTasks, 0);
  const auto errors = parallelFor(kTasks, 2, [&](std::size_t k) {
    ++calls[k];
    if (k % 10 == 3) throw std::runtime_error("task " + std::to_string(k) + " failed");
  });
  ASSERT_EQ(errors.size(), kTasks);
  for (std::size_t k = 0; k < kTasks; ++k) {
    EXPECT_EQ(calls[k], 1) << k;
    if (k % 10 == 3) EXPECT_EQ(errors[k], "task " + std::to_string(k) + " failed");
    else EXPECT_TRUE(errors[k].empty()) << k;
  }
}

TEST(ParallelFor, OutOfMemoryInOneTaskStopsTheLoopAndIsRethrown) {
  // Not a task error: the process is out of memory (a job worker's limit), so the tasks not yet
  // begun are skipped and the caller sees the std::bad_alloc.
  constexpr std::size_t kTasks = 1000;
  constexpr std::size_t kFailing = 5;
  for (int threads : {1, 2}) {
    std::atomic<std::size_t> ran{0};
    EXPECT_THROW(parallelFor(kTasks, threads,
                             [&](std::size_t k) {
                               ++ran;
                               if (k == kFailing) throw std::bad_alloc();
                             }),
                 std::bad_alloc);
    // On one thread the order is fixed: the tasks after the failing one never start. (On two,
    // the other thread may finish these trivial tasks before the failure is seen.)
    if (threads == 1) {
      EXPECT_EQ(ran.load(), kFailing + 1);
    }
  }
}

TEST(ParallelFor, BitIdenticalForOneAndTwoThreads) {
  constexpr std::size_t kTasks = 64;
  auto run = [&](int threads) {
    std::vector<double> out(kTasks);
    parallelFor(kTasks, threads, [&](std::size_t k) {
      double s = 0;
      for (int i = 1; i < 2000 + static_cast<int>(k) * 37; ++i) s += std::sin(i * 1e-3 * (k + 1)) / i;
      out[k] = s;
    });
    return out;
  };
  EXPECT_EQ(run(1), run(2));
}

TEST(ParallelFor, RejectsNegativeThreadCount) {
  EXPECT_THROW(parallelFor(1, -1, [](std::size_t) {}), ValidationError);
  EXPECT_GE(resolveThreads(0), 1);
}

}  // namespace
}  // namespace wheelset::optimiser
