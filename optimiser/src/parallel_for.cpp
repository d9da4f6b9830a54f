#include "wheelset/optimiser/parallel_for.hpp"

#include <omp.h>

#include <atomic>
#include <exception>
#include <new>
#include <optional>

#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

int availableThreads() { return omp_get_num_procs(); }

int resolveThreads(int requested) {
  require(requested >= 0, "threads", requested, "threads >= 0 (0: all cores)");
  return requested == 0 ? availableThreads() : requested;
}

std::vector<std::string> parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& task) {
  std::vector<std::string> errors(count);
  const int n = resolveThreads(threads);
  const long total = static_cast<long>(count);
  // The caller's cancellation reaches every task (the OpenMP threads have no token of their own);
  // once one task is stopped by it, the remaining tasks are skipped and the loop rethrows.
  const CancellationToken* token = currentCancellation();
  std::atomic<bool> stopped{false};
  std::atomic<bool> out_of_memory{false};
  std::optional<CancelledError> stop;
  // Each index writes only its own slot: no reduction across threads, so the results do not
  // depend on the number of threads or the schedule.
#pragma omp parallel for schedule(dynamic, 1) num_threads(n)
  for (long k = 0; k < total; ++k) {
    if (stopped.load()) continue;
    const CancellationScope scope(token);
    try {
      task(static_cast<std::size_t>(k));
    } catch (const CancelledError& e) {
#pragma omp critical(wheelset_parallel_for_stop)
      if (!stopped.exchange(true)) stop.emplace(e);
    } catch (const std::bad_alloc&) {
      // Out of memory is the process's state, not this task's: the rest would fail the same way
      // (under a job worker's memory limit the job fails "out of memory").
      out_of_memory = true;
      stopped = true;
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(k)] = e.what();
      if (errors[static_cast<std::size_t>(k)].empty()) errors[static_cast<std::size_t>(k)] = "unknown error";
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = "unknown error";
    }
  }
  if (out_of_memory) throw std::bad_alloc();
  if (stop) throw *stop;
  return errors;
}

}  // namespace wheelset::optimiser
