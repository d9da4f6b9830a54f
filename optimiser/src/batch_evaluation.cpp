#include "wheelset/optimiser/batch_evaluation.hpp"

#include <omp.h>

#include <exception>
#include <mutex>

#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::optimiser {

std::vector<CaseOutcome> evaluateBatch(const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs,
                                       int threads, const BatchProgress& progress) {
  std::vector<CaseOutcome> out(cases.size());
  const int n = resolveThreads(threads);
  const long total = static_cast<long>(cases.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
#pragma omp parallel num_threads(n)
  {
    // One evaluator per thread: its vertical-load cache is private, and reuse never changes a
    // result, so which thread takes which case does not matter.
    CaseEvaluator evaluator;
#pragma omp for schedule(dynamic, 1)
    for (long k = 0; k < total; ++k) {
      CaseOutcome& o = out[static_cast<std::size_t>(k)];
      try {
        o.values = evaluator.evaluate(cases[static_cast<std::size_t>(k)], outputs).values;
        o.ok = true;
      } catch (const std::exception& e) {
        o.error = e.what();
      } catch (...) {
        o.error = "unknown error";
      }
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress(++done, cases.size());
      }
    }
  }
  return out;
}

}  // namespace wheelset::optimiser
