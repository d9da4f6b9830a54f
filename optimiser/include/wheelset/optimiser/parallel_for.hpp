#pragma once
// Parallel evaluation of independent tasks over the cores (OpenMP). Each task writes into its
// own preallocated slot; a task that throws records its message in its own error slot and never
// takes the others down. Results are therefore bit-identical for any thread count and schedule.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace wheelset::optimiser {

/// Number of cores OpenMP sees.
int availableThreads();
/// 0 -> all cores; negative -> ValidationError naming `threads`.
int resolveThreads(int requested);

/// Runs task(k) for k in [0, count) on `threads` threads (0: all cores). Returns one entry per
/// task: empty on success, the exception's message otherwise. The caller's cancellation token
/// (numerics/cancellation.hpp) is installed in every task; a task stopped by it is not a task
/// error: the tasks not yet begun are skipped and the CancelledError is rethrown. Likewise a
/// std::bad_alloc (out of memory is the process's, not the task's): rethrown after the loop.
std::vector<std::string> parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& task);

}  // namespace wheelset::optimiser
