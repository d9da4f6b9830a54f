// tuneAllocatorForLargeResults (numerics/allocator_tuning.hpp): after it, a large block freed
// and allocated again reuses its pages, instead of faulting each 4 KB page in afresh.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstring>
#include <iostream>
#include <memory>

#include "wheelset/numerics/allocator_tuning.hpp"

namespace {

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// Faults of allocating, touching and freeing a block of `bytes`, after one warm-up round.
long faultsOfReallocating(std::size_t bytes) {
  auto touch = [&] {
    std::unique_ptr<char[]> p(new char[bytes]);
    std::memset(p.get(), 1, bytes);
    return p[bytes - 1];
  };
  volatile char sink = touch();
  const long before = minorFaults();
  sink = touch();
  (void)sink;
  return minorFaults() - before;
}

TEST(AllocatorTuning, ALargeBlockReusesItsPages) {
#if defined(__GLIBC__)
  constexpr std::size_t kBytes = 8 << 20;  // an 8 MiB result: 2048 pages of 4 KB
  constexpr long kReusedPagesMaxFaults = 64;  // a few pages of bookkeeping, not the block's 2048
  wheelset::tuneAllocatorForLargeResults();
  const long faults = faultsOfReallocating(kBytes);
  std::cout << "minor faults reallocating 8 MiB: " << faults << "\n";
  EXPECT_LT(faults, kReusedPagesMaxFaults);
#else
  GTEST_SKIP() << "glibc only";
#endif
}

}  // namespace
