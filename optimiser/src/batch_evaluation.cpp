#include "wheelset/optimiser/batch_evaluation.hpp"

#include <omp.h>

#include <exception>
#include <mutex>

#include "loop_stop.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::optimiser {

namespace {

template <class OutputsOf>
std::vector<CaseOutcome> evaluateAll(const std::vector<AnalysisCase>& cases, const OutputsOf& outputs_of, int threads,
                                     const BatchProgress& progress) {
  std::vector<CaseOutcome> out(cases.size());
  const int n = resolveThreads(threads);
  const long total = static_cast<long>(cases.size());
  std::mutex progress_mutex;
  std::size_t done = 0;
  // The caller's cancellation in every thread; a stopped case stops the batch (parallel_for.hpp).
  const CancellationToken* token = currentCancellation();
  detail::LoopStop stop;
#pragma omp parallel num_threads(n)
  {
    const CancellationScope scope(token);
    // One evaluator per thread: its vertical-load cache is private, and reuse never changes a
    // result, so which thread takes which case does not matter.
    CaseEvaluator evaluator;
#pragma omp for schedule(dynamic, 1)
    for (long k = 0; k < total; ++k) {
      CaseOutcome& o = out[static_cast<std::size_t>(k)];
      try {
        const auto i = static_cast<std::size_t>(k);
        if (!stop.run([&] { o.values = evaluator.evaluate(cases[i], outputs_of(i)).values; }))
          continue;  // stopped: neither a result nor a case error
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
  stop.rethrow();
  return out;
}

}  // namespace

std::vector<CaseOutcome> evaluateBatch(const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs,
                                       int threads, const BatchProgress& progress) {
  return evaluateAll(cases, [&](std::size_t) -> const std::vector<CaseOutput>& { return outputs; }, threads, progress);
}

std::vector<CaseOutcome> evaluateBatchEach(const std::vector<AnalysisCase>& cases,
                                           const std::vector<std::vector<CaseOutput>>& outputs, int threads,
                                           const BatchProgress& progress) {
  require(outputs.size() == cases.size(), "batch.outputs", static_cast<double>(outputs.size()),
          "one output list per case (" + std::to_string(cases.size()) + ")");
  return evaluateAll(cases, [&](std::size_t k) -> const std::vector<CaseOutput>& { return outputs[k]; }, threads,
                     progress);
}

}  // namespace wheelset::optimiser
