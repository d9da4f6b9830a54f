// The store's side of the evaluation cache, in its own unit so that the job workers, which have
// no store, link evaluation.cpp without the store and SQLite.
#include "evaluation.hpp"
#include "job_store.hpp"
#include "translate.hpp"

namespace wheelset::server {

std::optional<std::map<std::string, double>> StoreEvaluationCache::lookup(const std::string& case_json,
                                                                          const std::string& outputs_key) {
  return store_.cachedValues(modelVersion(), case_json, outputs_key);
}

void StoreEvaluationCache::store(const std::string& case_json, const std::string& outputs_key,
                                 const std::map<std::string, double>& values) {
  store_.storeValues(modelVersion(), case_json, outputs_key, values);
}

}  // namespace wheelset::server
