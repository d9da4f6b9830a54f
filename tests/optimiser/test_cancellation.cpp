// Cancellation through the optimiser (numerics/cancellation.hpp): the caller's token reaches the
// tasks of parallelFor and the cases of a batch on every thread, a stopped task or case is not a
// failure of its own but stops the loop, and the fits and the design optimisation end
// "cancelled" with the point they had instead of throwing.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>

#include "counting_probe.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/optimiser/batch_evaluation.hpp"
#include "wheelset/optimiser/design_optimisation.hpp"
#include "wheelset/optimiser/least_squares.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/optimiser/pareto.hpp"

namespace wheelset::optimiser {
namespace {

using test::CountingProbe;

TEST(Cancellation, ParallelForSkipsTheRemainingTasksAndRethrows) {
  constexpr std::size_t kTasks = 50, kCancelAt = 3;
  const CancellationToken t;
  const CancellationScope scope(&t);
  std::atomic<int> ran{0};
  EXPECT_THROW(parallelFor(kTasks, 1,
                           [&](std::size_t k) {
                             ++ran;
                             if (k == kCancelAt) t.cancel("stopped by the test");
                             checkCancelled("the task");
                           }),
               CancelledError);
  EXPECT_EQ(ran.load(), static_cast<int>(kCancelAt + 1));  // one thread: in order, then skipped
}

TEST(Cancellation, ParallelForCarriesTheTokenIntoEveryThread) {
  const CancellationToken t;
  t.cancel("stopped before the loop");
  const CancellationScope scope(&t);
  std::atomic<int> saw_token{0};
  EXPECT_THROW(parallelFor(8, 2,
                           [&](std::size_t) {
                             if (currentCancellation() == &t) ++saw_token;
                             checkCancelled("the task");
                           }),
               CancelledError);
  EXPECT_GE(saw_token.load(), 1);
}

TEST(Cancellation, AStoppedBatchThrowsInsteadOfFailingItsCases) {
  const CancellationToken t;
  t.cancel("the call's client went away");
  const CancellationScope scope(&t);
  const std::vector<AnalysisCase> cases(4);
  EXPECT_THROW(evaluateBatch(cases, {CaseOutput::kStabilityMargin}, 2), CancelledError);
}

TEST(Cancellation, AFitStoppedInsideAnEvaluationEndsCancelled) {
  // y = a t fitted to y = 2 t; the residual batch checks the token like the case evaluator does.
  LeastSquaresProblem p;
  p.parameters = {{"a", 1.0, -10.0, 10.0}};
  p.residual_count = 5;
  p.evaluate = [](const std::vector<std::vector<double>>& points) {
    checkCancelled("the residuals");
    std::vector<ResidualValues> out(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      out[k].ok = true;
      for (int i = 1; i <= 5; ++i) out[k].residuals.push_back(points[k][0] * i - 2.0 * i);
    }
    return out;
  };
  constexpr int kStopAtCheck = 3;  // after the first Jacobian, inside the first step
  const CountingProbe probe{.stop_at = kStopAtCheck};
  const CancellationToken t;
  t.setProbe(probe, "stopped by the test");
  const CancellationScope scope(&t);
  const LeastSquaresResult r = fitLeastSquares(p, {});
  EXPECT_EQ(r.status, FitStatus::kCancelled) << r.message;
}

TEST(Cancellation, ADesignOptimisationStoppedMidwayEndsCancelledWithItsLastPoint) {
  AnalysisCase quick;
  quick.line_spacing_hz = 0.5;  // 2000 lines: quick, same trends
  DesignProblem p = DesignProblem::reference(quick);
  DesignOptions o;
  o.time_recheck = false;
  o.threads = 1;
  // One check per case evaluation, three cases per point (two pads and the descending branch):
  // the reference design and the start point (6), one gradient (21) and a few line-search
  // points, then the stop.
  constexpr int kStopAtCheck = 40;
  const CountingProbe probe{.stop_at = kStopAtCheck};
  const CancellationToken t;
  t.setProbe(probe, "stopped by the test");
  const CancellationScope scope(&t);
  const DesignResult r = optimiseDesign(p, o);
  EXPECT_EQ(r.status, NlpStatus::kCancelled) << r.message;
  ASSERT_EQ(r.optimum.variables.size(), p.variables.size());
  for (const auto& v : p.variables) {
    const double x = r.optimum.variables.at(v.name);
    EXPECT_GE(x, v.lower) << v.name;
    EXPECT_LE(x, v.upper) << v.name;
  }
  EXPECT_FALSE(r.history.empty());  // stopped inside the Ipopt solve, not before it
  EXPECT_TRUE(std::isfinite(r.optimum.objective));
  EXPECT_LE(r.optimum.objective, r.reference.objective);  // Ipopt never accepts an uphill iterate here
}

TEST(Cancellation, AParetoFrontStoppedMidwayThrowsTheCancelAndSolvesNoFurtherPoint) {
  AnalysisCase quick;
  quick.line_spacing_hz = 0.5;  // 2000 lines: quick, same trends
  ParetoSpec spec;
  spec.problem = DesignProblem::reference(quick);
  spec.points = 10;
  DesignOptions o;
  o.threads = 1;
  // One check per case evaluation: well inside the loose anchor's solve (about 300 cases).
  constexpr int kStopAtCheck = 100;
  const CountingProbe probe{.stop_at = kStopAtCheck};
  const CancellationToken t;
  t.setProbe(probe, "stopped by the test");
  const CancellationScope scope(&t);
  int points = 0;
  EXPECT_THROW(paretoFront(spec, o, [&](const ParetoPoint&, int, int) { ++points; }), CancelledError);
  EXPECT_EQ(points, 0);  // stopped in the first solve: no point was reported
}

}  // namespace
}  // namespace wheelset::optimiser
