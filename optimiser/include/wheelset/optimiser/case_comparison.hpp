#pragma once
// Several analysis cases side by side: every named output of each case, its difference to the
// first case (the reference), and which case fields differ (a diff of the cases' JSON). An
// output a case cannot compute (the rebound frequency of an overdamped mode, no stationary
// regime at the operating point) is n/a with its reason; it never fails the comparison.
//
// The comparison is built through a batch evaluator, so that every route shares it: this
// machine's cores (localBatchEvaluator: evaluateBatch), a server's BatchEvaluate (the CLI's
// --server route), or outcomes already evaluated (compareOutcomes: e.g. an optimiser's
// reference and optimum per scenario). Rendering (text, JSON, CSV) is case_comparison_report.hpp.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/optimiser/batch_evaluation.hpp"

namespace wheelset::optimiser {

/// One output of one case: its value (SI, the unit of caseOutputs()), or why it has none.
struct ComparisonCell {
  std::optional<double> value;
  std::string error;  // the reason when there is no value, as the evaluator said it
  bool ok() const { return value.has_value(); }
};

/// A case's output against the reference case's (case 0).
struct ComparisonDifference {
  /// value - reference value, in the output's unit; none when either is n/a.
  std::optional<double> absolute;
  /// 100 * absolute / |reference value|, so the sign is the absolute difference's; 0 when the
  /// values are equal; none when either is n/a, or the reference is 0 and the value is not.
  std::optional<double> percent;
};

/// A case field whose value is not the same in every case: its JSON name (a top-level field
/// of AnalysisCase::toJson(), or "overrides.<key>" for a parameter override) and its value in
/// each case, in case order (null: unset, i.e. the parameter set's value, or no such override).
struct FieldDifference {
  std::string field;
  std::vector<nlohmann::json> values;
};

struct CaseComparison {
  std::vector<AnalysisCase> cases;             // cases[0] is the reference
  std::vector<std::string> labels;             // one per case, unique
  std::vector<CaseOutput> outputs;             // in the order shown
  std::vector<std::vector<ComparisonCell>> cells;  // cells[case][output]
  std::vector<FieldDifference> field_differences;  // sorted by field

  const ComparisonCell& cell(std::size_t case_index, std::size_t output_index) const {
    return cells.at(case_index).at(output_index);
  }
  /// Case `case_index`'s output against case 0's (case 0 itself: zero, unless n/a).
  ComparisonDifference difference(std::size_t case_index, std::size_t output_index) const;
  /// Whether some output of the case has a value (false: the case could not be evaluated at
  /// all, e.g. no stationary regime at its operating point).
  bool evaluated(std::size_t case_index) const;
};

/// Evaluates cases for outputs: one CaseOutcome per case, in order (a failed case records its
/// error and the batch goes on), as evaluateBatch and a server's BatchEvaluate do. It may
/// throw for the batch as a whole (cancelled, over a budget, the server unavailable).
using CaseBatchEvaluator =
    std::function<std::vector<CaseOutcome>(const std::vector<AnalysisCase>&, const std::vector<CaseOutput>&)>;

/// evaluateBatch on this machine; threads: 0 = all cores.
CaseBatchEvaluator localBatchEvaluator(int threads = 0);

/// Every output of every case, through `evaluate`: one batch of every case for every output;
/// then, for each case that failed, its outputs again in groups (each output alone, the
/// time-domain outputs together: they share one integration, and its failure is theirs), so
/// that only the outputs that cannot be computed are n/a, each with its own reason. The
/// evaluator is called once when every case succeeds, and at most once per group more.
/// ValidationError for no cases, labels not one per case or not unique, no or repeated outputs.
CaseComparison compareCases(const std::vector<AnalysisCase>& cases, const std::vector<std::string>& labels,
                            const std::vector<CaseOutput>& outputs, const CaseBatchEvaluator& evaluate);

/// The same from outcomes already evaluated, one per case in order (no evaluation): a failed
/// outcome makes each output n/a with its error; an output missing from a successful outcome
/// is n/a "not evaluated".
CaseComparison compareOutcomes(const std::vector<AnalysisCase>& cases, const std::vector<std::string>& labels,
                               const std::vector<CaseOutput>& outputs, const std::vector<CaseOutcome>& outcomes);

/// The case fields that are not the same in every case (the diff of their toJson()).
std::vector<FieldDifference> differingFields(const std::vector<AnalysisCase>& cases);

/// Whether an output comes from the time-domain integration (the "*_time_*" outputs: the
/// costly ones, an RK4 integration of the case's duration_s).
bool isTimeDomain(CaseOutput o);

}  // namespace wheelset::optimiser
