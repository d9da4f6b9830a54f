#include "wheelset/optimiser/parallel_for.hpp"

#include <omp.h>

#include <exception>

#include "loop_stop.hpp"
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
  detail::LoopStop stop;  // a cancellation or running out of memory (loop_stop.hpp)
  // Each index writes only its own slot: no reduction across threads, so the results do not
  // depend on the number of threads or the schedule.
#pragma omp parallel for schedule(dynamic, 1) num_threads(n)
  for (long k = 0; k < total; ++k) {
    const CancellationScope scope(token);
    try {
      stop.run([&] { task(static_cast<std::size_t>(k)); });
    } catch (const std::exception& e) {
      errors[static_cast<std::size_t>(k)] = e.what();
      if (errors[static_cast<std::size_t>(k)].empty()) errors[static_cast<std::size_t>(k)] = "unknown error";
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = "unknown error";
    }
  }
  stop.rethrow();
  return errors;
}

}  // namespace wheelset::optimiser
