// ComputeSlots (server/src/compute_slots.hpp): no more quick calls compute at once than its
// capacity, a waiting call proceeds as soon as a slot is released, and calls are admitted in
// arrival order.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <chrono>
#include <thread>
#include <vector>

#include "compute_slots.hpp"

namespace ws = wheelset::server;

namespace {

TEST(ComputeSlots, NoMoreCallsComputeAtOnceThanItsCapacity) {
  constexpr int kCapacity = 2, kCalls = 8;
  ws::ComputeSlots slots(kCapacity);
  std::atomic<int> now{0}, most{0}, done{0};
  std::vector<std::thread> calls;
  for (int i = 0; i < kCalls; ++i)
    calls.emplace_back([&] {
      grpc::ServerContext ctx;  // no deadline, never cancelled
      const ws::ComputeSlots::Slot slot = slots.acquire(&ctx);
      const int n = ++now;
      int m = most.load();
      while (n > m && !most.compare_exchange_weak(m, n)) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // long enough for the others to pile up
      --now;
      ++done;
    });
  for (auto& t : calls) t.join();
  EXPECT_EQ(done.load(), kCalls);
  EXPECT_EQ(most.load(), kCapacity);  // the others waited, and two did run together
}

TEST(ComputeSlots, AWaitingCallTakesTheReleasedSlot) {
  ws::ComputeSlots slots(1);
  grpc::ServerContext first_ctx, second_ctx;
  std::atomic<bool> second_in{false};
  std::thread second;
  {
    const ws::ComputeSlots::Slot held = slots.acquire(&first_ctx);
    second = std::thread([&] {
      double waited_ms = -1;
      const ws::ComputeSlots::Slot s = slots.acquire(&second_ctx, &waited_ms);
      EXPECT_GT(waited_ms, 0.0);
      second_in = true;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    EXPECT_FALSE(second_in.load()) << "the only slot is held";
  }  // released
  second.join();
  EXPECT_TRUE(second_in.load());
  EXPECT_THROW(ws::ComputeSlots(0), std::invalid_argument);
}

TEST(ComputeSlots, CallsAreAdmittedInArrivalOrder) {
  constexpr int kWaiters = 6;
  ws::ComputeSlots slots(1);
  grpc::ServerContext holder_ctx;
  std::vector<int> order;
  std::mutex order_mutex;
  std::vector<std::thread> waiters;
  {
    const ws::ComputeSlots::Slot held = slots.acquire(&holder_ctx);
    for (int i = 0; i < kWaiters; ++i) {
      waiters.emplace_back([&, i] {
        grpc::ServerContext ctx;
        const ws::ComputeSlots::Slot s = slots.acquire(&ctx);
        std::lock_guard lock(order_mutex);
        order.push_back(i);
      });
      // Each waiter in the queue before the next one arrives (its ticket taken).
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  for (auto& t : waiters) t.join();
  std::vector<int> expected(kWaiters);
  for (int i = 0; i < kWaiters; ++i) expected[i] = i;
  EXPECT_EQ(order, expected);
}

}  // namespace
