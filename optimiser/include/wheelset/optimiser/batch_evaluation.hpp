#pragma once
// Many analysis cases x named outputs, spread over the cores (OpenMP). Each case fills its own
// slot and every thread has its own CaseEvaluator, so the results are bit-identical for any
// thread count and schedule; a case that fails (no regime at that speed, an invalid value)
// records its reason and never takes the batch down.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "wheelset/case/case_evaluation.hpp"

namespace wheelset::optimiser {

struct CaseOutcome {
  bool ok = false;
  std::string error;                     // why the case failed (ok = false)
  std::map<std::string, double> values;  // output name -> value (ok = true)
};

/// Called after each finished case with the number done so far (from one thread at a time).
using BatchProgress = std::function<void(std::size_t done, std::size_t total)>;

/// threads: 0 = all cores. The caller's cancellation token reaches every case; when it stops one,
/// the batch throws that CancelledError (the cases are not failures). A std::bad_alloc in a case
/// stops the batch the same way and is rethrown.
std::vector<CaseOutcome> evaluateBatch(const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs,
                                       int threads = 0, const BatchProgress& progress = {});
/// The same with each case's own outputs (outputs[k] for cases[k]): a design problem's scenarios
/// need different outputs (a stability constraint no forced response), in one batch over the cores.
std::vector<CaseOutcome> evaluateBatchEach(const std::vector<AnalysisCase>& cases,
                                           const std::vector<std::vector<CaseOutput>>& outputs, int threads = 0,
                                           const BatchProgress& progress = {});

}  // namespace wheelset::optimiser
