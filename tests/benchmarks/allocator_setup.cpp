// Every benchmark program runs with the allocator settings of the project's programs
// (wheelset/numerics/allocator_tuning.hpp), set before main, so that the figures are the ones
// the CLI and the server see.
#include "wheelset/numerics/allocator_tuning.hpp"

namespace {
const bool kTuned = [] {
  wheelset::tuneAllocatorForLargeResults();
  return true;
}();
}  // namespace
