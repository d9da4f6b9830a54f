#pragma once
// The work budget of a request: what a case evaluation or an analysis will cost — core-seconds,
// peak memory, result size — estimated from the case and its options before any work is done.
// The cost model counts the work's units (load lines, RK4 steps, grid points, samples, cases)
// and prices each with a per-unit cost measured on this machine (work_estimate.cpp; checked by
// tests/benchmarks/work_estimate_check: within 2x of the measured time and peak memory over the
// range the server's default limits allow). A front-end compares the estimate with its limits
// (checkBudget) and refuses what is over them, naming the budget, the estimate and the field
// that drives it; the server's limits are flags, the command line's the machine's memory.

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_evaluation.hpp"

namespace wheelset {

struct WorkEstimate {
  double cpu_seconds = 0;   // core-seconds of computation
  double peak_bytes = 0;    // memory the work needs at its peak, above the process's own
  double result_bytes = 0;  // the result as sent or stored (protobuf: 8 B per number)
  /// The request field that drives the estimate most (e.g. "case.duration_s"): what to change.
  std::string driver;
};
/// Work done one after the other: times and results add, the peak is the larger one; the
/// driver is the costlier part's.
WorkEstimate then(const WorkEstimate& a, const WorkEstimate& b);
/// `count` pieces of the same work, `concurrent` of them at once (their memory side by side).
WorkEstimate repeated(const WorkEstimate& one, double count, int concurrent = 1);

struct WorkLimits {
  double max_cpu_seconds = std::numeric_limits<double>::infinity();
  double max_memory_bytes = std::numeric_limits<double>::infinity();
  double max_result_bytes = std::numeric_limits<double>::infinity();
  /// How a user changes each limit (e.g. "--max-job-seconds"), for the message.
  std::string cpu_flag, memory_flag, result_flag;
};
/// The command line's limits: the machine's physical memory (less what it needs to keep
/// running); no time or result-size limit (the user waits for their own work).
WorkLimits localLimits();
double machineMemoryBytes();

/// Over budget: names the budget, the estimate, the limit and the field to change.
class BudgetError : public std::runtime_error {
 public:
  BudgetError(std::string budget, double estimate, double limit, std::string field, const std::string& message);
  const std::string& budget() const { return budget_; }  // "time", "memory" or "result size"
  double estimate() const { return estimate_; }
  double limit() const { return limit_; }
  const std::string& field() const { return field_; }

 private:
  std::string budget_;
  double estimate_, limit_;
  std::string field_;
};
/// Throws BudgetError when the estimate exceeds a limit; `work` names it in the message
/// (e.g. "this forced response").
void checkBudget(const WorkEstimate& e, const WorkLimits& limits, const std::string& work);

/// One case evaluated for the outputs; `case_field` is how the request names the case
/// ("case", "cases[3]", "request.case") so that the driver is named as the user typed it.
WorkEstimate estimateEvaluation(const AnalysisCase& c, const std::vector<CaseOutput>& outputs,
                                const std::string& case_field = "case");
/// One analysis (runAnalysis) of the case with its options (options.field names them).
WorkEstimate estimateAnalysis(AnalysisKind k, const AnalysisCase& c, const AnalysisOptions& o,
                              const std::string& case_field = "case");

}  // namespace wheelset
