#pragma once
// Case evaluations through the library, answered from the store's evaluation cache when the
// same (model version, resolved case JSON, outputs) was evaluated before.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "job_store.hpp"
#include "wheelset/case/case_evaluation.hpp"

namespace wheelset::server {

struct Evaluated {
  bool ok = false;
  std::string error;
  std::map<std::string, double> values;  // requested outputs only
  double static_friction = 0;            // one case (evaluateOne) only
  double speed_m_s = 0;
  std::string case_json;
  bool cached = false;
};

/// One case from the cache, if it was evaluated before (nullopt otherwise).
std::optional<Evaluated> cachedOne(JobStore& store, const AnalysisCase& c, const std::vector<CaseOutput>& outputs);
/// One case; throws what the library throws (ValidationError, ConvergenceError, ...).
Evaluated evaluateOne(JobStore& store, const AnalysisCase& c, const std::vector<CaseOutput>& outputs);
/// Many cases over the cores (optimiser::evaluateBatch for the ones not cached); a failed case
/// is reported in its slot. threads: 0 = all cores.
std::vector<Evaluated> evaluateMany(JobStore& store, const std::vector<AnalysisCase>& cases,
                                    const std::vector<CaseOutput>& outputs, int threads = 0);

}  // namespace wheelset::server
