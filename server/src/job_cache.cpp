#include "job_cache.hpp"

#include "evaluation.hpp"
#include "wheelset/optimiser/design_study.hpp"
#include "translate.hpp"
#include "wheelset/numerics/cancellation.hpp"

namespace wheelset::server {

namespace {

constexpr std::size_t kLookupsPerCancellationCheck = 64;  // some 2 ms of lookups

v1::CaseResult entry(const std::string& case_json, const std::map<std::string, double>& values) {
  v1::CaseResult e;
  e.set_case_json(case_json);
  for (const auto& [k, v] : values) (*e.mutable_values())[k] = v;
  return e;
}

}  // namespace

std::vector<v1::CaseResult> cachedEntriesFor(JobStore& store, const v1::JobRequest& request) {
  StoreEvaluationCache cache(store);
  std::vector<v1::CaseResult> hits;
  if (request.has_study()) {
    const optimiser::StudySpec spec = toStudySpec(request.study());
    const std::string key = outputsKey(spec.outputs);
    const auto points = optimiser::studyPoints(spec);
    for (std::size_t begin = 0; begin < points.size(); begin += kLookupsPerCancellationCheck) {
      // 30 000 cases take about a second to look up: a cancel stops the lookup.
      checkCancelled("the study's evaluation-cache lookup");
      for (const AnalysisCase& c : optimiser::expandStudy(spec, points, begin, begin + kLookupsPerCancellationCheck).cases) {
        const std::string json = c.toJson().dump();
        if (auto hit = cache.lookup(json, key)) hits.push_back(entry(json, *hit));
      }
    }
  } else if (request.has_forced()) {
    const ForcedSpec spec = toForcedSpec(request.forced());
    const std::string json = spec.analysis_case.toJson().dump();
    if (auto hit = cache.lookup(json, outputsKey(spec.outputs))) hits.push_back(entry(json, *hit));
  }
  return hits;
}

void storeComputedValues(JobStore& store, const v1::JobRequest& request, const v1::JobResult& result) {
  StoreEvaluationCache cache(store);
  if (request.has_study() && result.has_study()) {
    const std::string key = outputsKey(toStudySpec(request.study()).outputs);
    for (const auto& row : result.study().rows()) {
      const v1::CaseResult& r = row.result();
      if (r.ok() && !r.cached())
        cache.store(r.case_json(), key, std::map<std::string, double>(r.values().begin(), r.values().end()));
    }
  } else if (request.has_forced() && result.has_forced()) {
    const ForcedSpec spec = toForcedSpec(request.forced());
    const v1::ForcedResult& f = result.forced();
    std::map<std::string, double> values(f.values().begin(), f.values().end());
    values[kStaticFrictionKey] = f.static_friction();
    values[kSpeedKey] = f.speed_m_s();
    cache.store(f.case_json(), outputsKey(spec.outputs), values);
  }
}

}  // namespace wheelset::server
