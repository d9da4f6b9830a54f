#pragma once
// Case evaluations through the library, answered from the store's evaluation cache when the
// same (model version, resolved case JSON, outputs) was evaluated before.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/case/case_evaluation.hpp"

namespace wheelset::server {

class JobStore;

struct Evaluated {
  bool ok = false;
  std::string error;
  std::map<std::string, double> values;  // requested outputs only
  double static_friction = 0;            // one case (evaluateOne) only
  double speed_m_s = 0;
  std::string case_json;
  bool cached = false;
};

/// Where evaluations are looked up and kept: the store (StoreEvaluationCache, in the server) or
/// the entries the server resolved for a job before it started its worker (job_cache.hpp).
class EvaluationCache {
 public:
  virtual ~EvaluationCache() = default;
  virtual std::optional<std::map<std::string, double>> lookup(const std::string& case_json,
                                                              const std::string& outputs_key) = 0;
  virtual void store(const std::string& case_json, const std::string& outputs_key,
                     const std::map<std::string, double>& values) = 0;
};

/// The store's cache under this server's model version.
class StoreEvaluationCache final : public EvaluationCache {
 public:
  explicit StoreEvaluationCache(JobStore& store) : store_(store) {}
  std::optional<std::map<std::string, double>> lookup(const std::string& case_json,
                                                      const std::string& outputs_key) override;
  void store(const std::string& case_json, const std::string& outputs_key,
             const std::map<std::string, double>& values) override;

 private:
  JobStore& store_;
};

/// The cache key of a list of outputs ("a,b,c").
std::string outputsKey(const std::vector<CaseOutput>& outputs);
/// The operating-point figures kept in a cache entry next to the outputs (not output names).
inline constexpr const char* kStaticFrictionKey = "@static_friction";
inline constexpr const char* kSpeedKey = "@speed_m_s";

/// One case from the cache, if it was evaluated before (nullopt otherwise).
std::optional<Evaluated> cachedOne(EvaluationCache& cache, const AnalysisCase& c, const std::vector<CaseOutput>& outputs);
/// One case; throws what the library throws (ValidationError, ConvergenceError, ...).
Evaluated evaluateOne(EvaluationCache& cache, const AnalysisCase& c, const std::vector<CaseOutput>& outputs);
/// Many cases over the cores (optimiser::evaluateBatch for the ones not cached); a failed case
/// is reported in its slot. threads: 0 = all cores.
std::vector<Evaluated> evaluateMany(EvaluationCache& cache, const std::vector<AnalysisCase>& cases,
                                    const std::vector<CaseOutput>& outputs, int threads = 0);

/// The same through the store's cache (the quick calls).
inline std::optional<Evaluated> cachedOne(JobStore& store, const AnalysisCase& c, const std::vector<CaseOutput>& outputs) {
  StoreEvaluationCache cache(store);
  return cachedOne(cache, c, outputs);
}
inline Evaluated evaluateOne(JobStore& store, const AnalysisCase& c, const std::vector<CaseOutput>& outputs) {
  StoreEvaluationCache cache(store);
  return evaluateOne(cache, c, outputs);
}
inline std::vector<Evaluated> evaluateMany(JobStore& store, const std::vector<AnalysisCase>& cases,
                                           const std::vector<CaseOutput>& outputs, int threads = 0) {
  StoreEvaluationCache cache(store);
  return evaluateMany(cache, cases, outputs, threads);
}

}  // namespace wheelset::server
