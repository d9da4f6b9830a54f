#include "design_model.hpp"

#include <algorithm>
#include <cmath>

namespace wheelset::optimiser::detail {

DesignModel::DesignModel(const DesignProblem& p, int threads)
    : p_(p), threads_(threads), objective_scenarios_(p.objectiveScenarios()), constraints_(p.expandedConstraints()),
      outputs_(p.scenarios.size()) {
  auto add = [](std::vector<CaseOutput>& list, CaseOutput o) {
    if (std::find(list.begin(), list.end(), o) == list.end()) list.push_back(o);
  };
  for (std::size_t s : objective_scenarios_) add(outputs_[s], p.objective);
  for (const auto& c : constraints_) add(outputs_[c.scenario], p.constraints[c.bound].output);
  for (const auto& c : constraints_) {
    const OutputBound& b = p.constraints[c.bound];
    double s = 0;
    for (double v : {b.lower, b.upper})
      if (std::isfinite(v)) s = std::max(s, std::abs(v));
    scale_.push_back(s > 0 ? s : 1.0);
  }
  slot_.assign(p.scenarios.size(), 0);
  for (std::size_t s = 0; s < p.scenarios.size(); ++s)
    if (!outputs_[s].empty()) slot_[s] = per_point_++;
}

AnalysisCase DesignModel::caseAt(std::size_t scenario, const std::vector<double>& x) const {
  AnalysisCase c = p_.scenarios[scenario].analysis_case;
  for (std::size_t i = 0; i < x.size(); ++i) c.set(p_.variables[i].name, x[i]);
  return c;
}

std::vector<PointValues> DesignModel::evaluate(const std::vector<std::vector<double>>& points) {
  const std::size_t ns = p_.scenarios.size();
  std::vector<AnalysisCase> cases;
  std::vector<std::vector<CaseOutput>> outputs;
  for (const auto& x : points)
    for (std::size_t s = 0; s < ns; ++s) {
      if (outputs_[s].empty()) continue;  // neither in the objective nor constrained
      cases.push_back(caseAt(s, x));
      outputs.push_back(outputs_[s]);
    }
  const std::vector<CaseOutcome> r = evaluateBatchEach(cases, outputs, threads_);
  count(cases.size());
  std::vector<PointValues> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    PointValues& v = out[i];
    v.ok = true;
    auto outcome = [&](std::size_t s) -> const CaseOutcome& { return r[i * per_point_ + slot_[s]]; };
    for (std::size_t s = 0; s < ns && v.ok; ++s)
      if (!outputs_[s].empty() && !outcome(s).ok) {
        v.ok = false;
        v.error = p_.scenarios[s].name + ": " + outcome(s).error;
      }
    if (!v.ok) continue;
    for (std::size_t s : objective_scenarios_) v.objectives.push_back(outcome(s).values.at(info(p_.objective).name));
    for (std::size_t q = 0; q < constraints_.size(); ++q) {
      const auto& c = constraints_[q];
      v.constraints.push_back(outcome(c.scenario).values.at(info(p_.constraints[c.bound].output).name) / scale_[q]);
    }
  }
  return out;
}

std::vector<double> DesignModel::unscaled(const std::vector<double>& constraints) const {
  std::vector<double> out = constraints;
  for (std::size_t q = 0; q < out.size(); ++q) out[q] *= scale_[q];
  return out;
}

double DesignModel::aggregate(const std::vector<double>& f) const {
  if (p_.aggregation == Aggregation::kWorstCase) return *std::max_element(f.begin(), f.end());
  double sw = 0, sum = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double w = p_.scenarios[objective_scenarios_[k]].weight;
    sw += w;
    sum += w * f[k];
  }
  return sum / sw;
}

}  // namespace wheelset::optimiser::detail
