// The work budget (case/work_estimate.hpp): the estimate counts the same units the work does
// (the time domain's steps and record, the load lines), grows with them as the work does, and a
// budget over its limit is refused naming the budget, the estimate, the limit and the field to
// change. The per-unit costs themselves are checked against measurement by
// tests/benchmarks/work_estimate_check (machine-dependent, so not a test).
#include <gtest/gtest.h>

#include <cmath>

#include "wheelset/case/work_estimate.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"

namespace wheelset {
namespace {

AnalysisCase withField(const char* name, double value) {
  AnalysisCase c;
  c.set(name, value);
  return c;
}

const std::vector<CaseOutput> kTime{CaseOutput::kTractionForceRmsTime};
const std::vector<CaseOutput> kLinear{CaseOutput::kTractionForceRms};

TEST(WorkEstimate, TheTimeDomainSizeIsTheOneTheResponseLaysOut) {
  // A step that does not divide the load period is rounded down; the record is rounded up to
  // whole periods. The estimate's count and the response's record must agree exactly.
  const AdhesionLimitCase c = adhesionLimitCase();
  ForcedResponseOptions o;
  o.time_step_s = 1.7e-4;
  o.transient_s = 1.0;
  o.record_s = 5.0;
  const double df = c.loads.frequency_hz[1] - c.loads.frequency_hz[0];
  const ForcedResponseSize z = forcedResponseSize(o, df);
  const ForcedResponse r = forcedResponse(c.model, c.regime, c.loads, o);
  EXPECT_EQ(static_cast<long>(r.channels[0].series.size()), z.recorded_steps);
  EXPECT_DOUBLE_EQ(r.record_s, z.record_s);
  EXPECT_DOUBLE_EQ(r.sample_rate_hz, 1.0 / z.step_s);
}

TEST(WorkEstimate, TimeDomainCostGrowsWithTheStepsAndNothingElse) {
  // 4 s transient + 26 s record (rounded to 28 s) against 4 + 116 s: 120/32 times the steps.
  constexpr double kStepsRatio = 124.0 / 32.0;
  // The case's own setup and its loads do not grow with the duration.
  constexpr double kFixedPartShare = 0.1;
  const WorkEstimate a = estimateEvaluation(AnalysisCase{}, kTime), b = estimateEvaluation(withField("duration_s", 120), kTime);
  EXPECT_GT(b.cpu_seconds / a.cpu_seconds, kStepsRatio * (1 - kFixedPartShare));
  EXPECT_LT(b.cpu_seconds / a.cpu_seconds, kStepsRatio);
  EXPECT_GT(b.peak_bytes, a.peak_bytes);
  EXPECT_EQ(b.driver, "case.duration_s");
  // Half the step: about twice the steps, and the step is named too.
  const WorkEstimate h = estimateEvaluation(withField("time_step_s", 1.25e-4), kTime);
  EXPECT_GT(h.cpu_seconds / a.cpu_seconds, 2 * (1 - kFixedPartShare));
  EXPECT_EQ(h.driver, "case.duration_s or case.time_step_s");
  // The linearised outputs do not integrate: the duration does not matter to them.
  EXPECT_DOUBLE_EQ(estimateEvaluation(withField("duration_s", 1e4), kLinear).cpu_seconds,
                   estimateEvaluation(AnalysisCase{}, kLinear).cpu_seconds);
}

TEST(WorkEstimate, LinesGrowAsTheSpacingShrinks) {
  const WorkEstimate a = estimateAnalysis(AnalysisKind::kSpectra, AnalysisCase{}, {});
  const WorkEstimate b = estimateAnalysis(AnalysisKind::kSpectra, withField("line_spacing_hz", 0.025), {});
  EXPECT_GT(b.result_bytes, 9 * a.result_bytes);  // 10 times the lines, plus a fixed summary
  EXPECT_EQ(b.driver, "case.line_spacing_hz");
  // A stability margin needs no loads at all.
  EXPECT_DOUBLE_EQ(estimateEvaluation(withField("line_spacing_hz", 0.025), {CaseOutput::kStabilityMargin}).cpu_seconds,
                   estimateEvaluation(AnalysisCase{}, {CaseOutput::kStabilityMargin}).cpu_seconds);
}

TEST(WorkEstimate, OptionsAreNamedAsTheFrontEndTypesThem) {
  const AnalysisOptions o({{"duration", "1e6"}, {"sample-rate", "10000"}}, "request.options.");
  const WorkEstimate e = estimateAnalysis(AnalysisKind::kForces, AnalysisCase{}, o, "request.case");
  EXPECT_EQ(e.driver, "request.options.duration x request.options.sample-rate");
}

TEST(WorkEstimate, OverBudgetIsRefusedNamingBudgetEstimateLimitAndField) {
  // The reproduction of issue 15: 1e5 s in the time domain grew a server to GBs.
  const WorkEstimate e = estimateEvaluation(withField("duration_s", 1e5), kTime);
  WorkLimits limits;
  limits.max_memory_bytes = 4.0 * (1 << 30);
  limits.memory_flag = "--max-request-memory-mb";
  try {
    checkBudget(e, limits, "this evaluation");
    FAIL() << "no BudgetError";
  } catch (const BudgetError& b) {
    EXPECT_EQ(b.budget(), "memory");
    EXPECT_EQ(b.field(), "case.duration_s");
    EXPECT_DOUBLE_EQ(b.estimate(), e.peak_bytes);
    EXPECT_DOUBLE_EQ(b.limit(), limits.max_memory_bytes);
    const std::string m = b.what();
    EXPECT_NE(m.find("--max-request-memory-mb"), std::string::npos) << m;
    EXPECT_NE(m.find("change case.duration_s"), std::string::npos) << m;
  }
  limits.max_memory_bytes = std::numeric_limits<double>::infinity();
  limits.max_cpu_seconds = 60;
  EXPECT_THROW(checkBudget(e, limits, "this evaluation"), BudgetError);
  EXPECT_NO_THROW(checkBudget(estimateEvaluation(AnalysisCase{}, kTime), limits, "this evaluation"));
  limits.max_result_bytes = 1.0;
  EXPECT_THROW(checkBudget(estimateEvaluation(AnalysisCase{}, kTime), limits, "this evaluation"), BudgetError);
}

TEST(WorkEstimate, ANonFiniteEstimateIsNeverWithinBudget) {
  WorkEstimate e;
  e.cpu_seconds = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(checkBudget(e, WorkLimits{}, "x"), BudgetError);
  e.cpu_seconds = std::numeric_limits<double>::infinity();
  EXPECT_THROW(checkBudget(e, WorkLimits{}, "x"), BudgetError);
}

TEST(WorkEstimate, RepeatedWorkAddsTimeAndKeepsOnlyTheConcurrentMemory) {
  const WorkEstimate one{2.0, 10.0, 3.0, "x"};
  const WorkEstimate many = repeated(one, 100, 2);
  EXPECT_DOUBLE_EQ(many.cpu_seconds, 200.0);
  EXPECT_DOUBLE_EQ(many.peak_bytes, 20.0);
  EXPECT_DOUBLE_EQ(many.result_bytes, 300.0);
  const WorkEstimate both = then(one, WorkEstimate{5.0, 4.0, 1.0, "y"});
  EXPECT_DOUBLE_EQ(both.cpu_seconds, 7.0);
  EXPECT_DOUBLE_EQ(both.peak_bytes, 10.0);
  EXPECT_EQ(both.driver, "y");  // the costlier part names the field
}

}  // namespace
}  // namespace wheelset
