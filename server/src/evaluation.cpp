#include "evaluation.hpp"

#include "translate.hpp"
#include "wheelset/optimiser/batch_evaluation.hpp"

namespace wheelset::server {

std::string outputsKey(const std::vector<CaseOutput>& outputs) {
  std::string k;
  for (CaseOutput o : outputs) k += std::string(k.empty() ? "" : ",") + info(o).name;
  return k;
}

std::optional<Evaluated> cachedOne(EvaluationCache& cache, const AnalysisCase& c, const std::vector<CaseOutput>& outputs) {
  Evaluated r;
  r.case_json = c.toJson().dump();
  auto hit = cache.lookup(r.case_json, outputsKey(outputs));
  if (!hit || !hit->count(kStaticFrictionKey) || !hit->count(kSpeedKey)) return std::nullopt;
  r.ok = r.cached = true;
  for (auto& [k, v] : *hit) {
    if (k == kStaticFrictionKey) r.static_friction = v;
    else if (k == kSpeedKey) r.speed_m_s = v;
    else r.values[k] = v;
  }
  return r;
}

Evaluated evaluateOne(EvaluationCache& cache, const AnalysisCase& c, const std::vector<CaseOutput>& outputs) {
  if (auto hit = cachedOne(cache, c, outputs)) return *hit;
  Evaluated r;
  r.case_json = c.toJson().dump();
  const std::string key = outputsKey(outputs);
  CaseEvaluator evaluator;
  CaseEvaluation e = evaluator.evaluate(c, outputs);
  r.ok = true;
  r.values = e.values;
  r.static_friction = e.static_friction;
  r.speed_m_s = e.speed_m_s;
  auto stored = r.values;
  stored[kStaticFrictionKey] = r.static_friction;
  stored[kSpeedKey] = r.speed_m_s;
  cache.store(r.case_json, key, stored);
  return r;
}

std::vector<Evaluated> evaluateMany(EvaluationCache& cache, const std::vector<AnalysisCase>& cases,
                                    const std::vector<CaseOutput>& outputs, int threads) {
  const std::string key = outputsKey(outputs);
  std::vector<Evaluated> out(cases.size());
  std::vector<AnalysisCase> todo;
  std::vector<std::size_t> slots;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    out[i].case_json = cases[i].toJson().dump();
    if (auto hit = cache.lookup(out[i].case_json, key)) {
      out[i].ok = out[i].cached = true;
      for (auto& [k, v] : *hit)
        if (k.empty() || k[0] != '@') out[i].values[k] = v;
    } else {
      todo.push_back(cases[i]);
      slots.push_back(i);
    }
  }
  if (todo.empty()) return out;
  const auto outcomes = optimiser::evaluateBatch(todo, outputs, threads);
  for (std::size_t k = 0; k < todo.size(); ++k) {
    Evaluated& r = out[slots[k]];
    r.ok = outcomes[k].ok;
    r.error = outcomes[k].error;
    r.values = outcomes[k].values;
    // Only the outputs are known here: an entry without the operating-point figures, which
    // evaluateOne then evaluates again (and completes).
    if (r.ok) cache.store(r.case_json, key, r.values);
  }
  return out;
}

}  // namespace wheelset::server
