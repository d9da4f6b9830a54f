#pragma once
// A cancellation probe (numerics/cancellation.hpp) that says "stop" from its n-th call on and
// counts every call, so that a test knows at which check a loop stopped.
#include <atomic>
#include <memory>

namespace wheelset::test {

struct CountingProbe {
  std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
  int stop_at;
  bool operator()() const { return ++*calls >= stop_at; }
};

}  // namespace wheelset::test
