#include "wheelset/optimiser/case_comparison.hpp"

#include <cmath>
#include <map>
#include <set>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

constexpr const char* kNotEvaluated = "not evaluated";

void validateShape(const std::vector<AnalysisCase>& cases, const std::vector<std::string>& labels,
                   const std::vector<CaseOutput>& outputs) {
  if (cases.empty()) throw ValidationError("cases", "0", "a comparison has at least one case");
  if (labels.size() != cases.size())
    throw ValidationError("labels", std::to_string(labels.size()),
                          "one label per case (" + std::to_string(cases.size()) + " cases)");
  std::set<std::string> seen;
  for (const std::string& l : labels) {
    if (l.empty()) throw ValidationError("labels", "''", "a label is not empty");
    if (!seen.insert(l).second) throw ValidationError("labels", "'" + l + "'", "the labels are unique");
  }
  if (outputs.empty()) throw ValidationError("outputs", "none", "a comparison has at least one output");
  std::set<CaseOutput> once;
  for (CaseOutput o : outputs)
    if (!once.insert(o).second)
      throw ValidationError("outputs", "'" + std::string(info(o).name) + "'", "each output is named once");
}

CaseComparison skeleton(const std::vector<AnalysisCase>& cases, const std::vector<std::string>& labels,
                        const std::vector<CaseOutput>& outputs) {
  validateShape(cases, labels, outputs);
  CaseComparison c;
  c.cases = cases;
  c.labels = labels;
  c.outputs = outputs;
  c.cells.assign(cases.size(), std::vector<ComparisonCell>(outputs.size()));
  c.field_differences = differingFields(cases);
  return c;
}

// One outcome into the cells of `case_index` for the outputs at `output_indices`.
void fill(CaseComparison& c, std::size_t case_index, const std::vector<std::size_t>& output_indices,
          const CaseOutcome& outcome) {
  for (std::size_t o : output_indices) {
    ComparisonCell& cell = c.cells[case_index][o];
    cell = ComparisonCell{};
    if (!outcome.ok) {
      cell.error = outcome.error.empty() ? "unknown error" : outcome.error;
      continue;
    }
    const auto it = outcome.values.find(info(c.outputs[o]).name);
    if (it == outcome.values.end()) cell.error = kNotEvaluated;
    else cell.value = it->second;
  }
}

std::vector<CaseOutcome> checked(std::vector<CaseOutcome> outcomes, std::size_t expected) {
  if (outcomes.size() != expected)
    throw std::logic_error("the batch evaluator returned " + std::to_string(outcomes.size()) + " outcomes for " +
                           std::to_string(expected) + " cases");
  return outcomes;
}

void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  // An object's fields one by one (no overrides: no fields; a case with one differs in its key).
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
    return;
  }
  out[prefix] = j;
}

}  // namespace

bool isTimeDomain(CaseOutput o) {
  using O = CaseOutput;
  switch (o) {
    case O::kTractionForceRmsTime: case O::kMotorTorqueRmsTime: case O::kFrictionWheel1RmsTime:
    case O::kFrictionWheel2RmsTime: case O::kCouplingTorqueRmsTime:
      return true;
    default:
      return false;
  }
}

ComparisonDifference CaseComparison::difference(std::size_t case_index, std::size_t output_index) const {
  const ComparisonCell& ref = cell(0, output_index);
  const ComparisonCell& x = cell(case_index, output_index);
  ComparisonDifference d;
  if (!ref.ok() || !x.ok()) return d;
  d.absolute = *x.value - *ref.value;
  if (*d.absolute == 0) d.percent = 0.0;
  else if (*ref.value != 0) d.percent = 100.0 * *d.absolute / std::abs(*ref.value);
  return d;
}

bool CaseComparison::evaluated(std::size_t case_index) const {
  for (const ComparisonCell& cell : cells.at(case_index))
    if (cell.ok()) return true;
  return false;
}

CaseBatchEvaluator localBatchEvaluator(int threads) {
  return [threads](const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs) {
    return evaluateBatch(cases, outputs, threads);
  };
}

CaseComparison compareCases(const std::vector<AnalysisCase>& cases, const std::vector<std::string>& labels,
                            const std::vector<CaseOutput>& outputs, const CaseBatchEvaluator& evaluate) {
  CaseComparison c = skeleton(cases, labels, outputs);
  std::vector<std::size_t> all(outputs.size());
  for (std::size_t o = 0; o < all.size(); ++o) all[o] = o;
  const std::vector<CaseOutcome> first = checked(evaluate(cases, outputs), cases.size());
  std::vector<std::size_t> failed;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    fill(c, k, all, first[k]);
    if (!first[k].ok) failed.push_back(k);
  }
  if (failed.empty()) return c;

  // The failed cases again, one group of outputs at a time: a case's outcome fails as a whole
  // when one output fails, so only a smaller request tells which outputs have values.
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> time_group;
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    if (isTimeDomain(outputs[o])) time_group.push_back(o);
    else groups.push_back({o});
  }
  if (!time_group.empty()) groups.push_back(time_group);
  if (groups.size() == 1) return c;  // the first batch was this group: its errors stand
  std::vector<AnalysisCase> again;
  for (std::size_t k : failed) again.push_back(cases[k]);
  for (const auto& group : groups) {
    std::vector<CaseOutput> requested;
    for (std::size_t o : group) requested.push_back(outputs[o]);
    const std::vector<CaseOutcome> r = checked(evaluate(again, requested), again.size());
    for (std::size_t i = 0; i < failed.size(); ++i) fill(c, failed[i], group, r[i]);
  }
  return c;
}

CaseComparison compareOutcomes(const std::vector<AnalysisCase>& cases, const std::vector<std::string>& labels,
                               const std::vector<CaseOutput>& outputs, const std::vector<CaseOutcome>& outcomes) {
  CaseComparison c = skeleton(cases, labels, outputs);
  if (outcomes.size() != cases.size())
    throw ValidationError("outcomes", std::to_string(outcomes.size()),
                          "one outcome per case (" + std::to_string(cases.size()) + " cases)");
  std::vector<std::size_t> all(outputs.size());
  for (std::size_t o = 0; o < all.size(); ++o) all[o] = o;
  for (std::size_t k = 0; k < cases.size(); ++k) fill(c, k, all, outcomes[k]);
  return c;
}

std::vector<FieldDifference> differingFields(const std::vector<AnalysisCase>& cases) {
  std::vector<std::map<std::string, nlohmann::json>> flat(cases.size());
  std::set<std::string> fields;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    flatten(cases[k].toJson(), "", flat[k]);
    for (const auto& [f, v] : flat[k]) fields.insert(f);
  }
  std::vector<FieldDifference> out;
  for (const std::string& f : fields) {
    FieldDifference d{f, {}};
    for (const auto& m : flat) {
      const auto it = m.find(f);
      d.values.push_back(it == m.end() ? nlohmann::json() : it->second);
    }
    bool same = true;
    for (const auto& v : d.values) same = same && v == d.values.front();
    if (!same) out.push_back(std::move(d));
  }
  return out;
}

}  // namespace wheelset::optimiser
