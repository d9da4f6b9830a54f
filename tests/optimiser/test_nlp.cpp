// Ipopt design-optimisation layer against problems with known optima (hs071, Rosenbrock with
// and without an active bound, minimax and weighted paraboloids, a double well), and its
// contracts: points inside the bounds, caching, cancellation, failed evaluations, thread-count
// independence, reproducible multi-start, validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "wheelset/optimiser/nlp.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

using Point = std::vector<double>;
using PointFunction = std::function<PointValues(const Point&)>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Every batch the optimiser asked for, in order.
struct Recorder {
  std::vector<std::vector<Point>> batches;
  std::size_t points() const {
    std::size_t n = 0;
    for (const auto& b : batches) n += b.size();
    return n;
  }
};

// A batch function over a pointwise model, evaluated with parallelFor into per-point slots.
BatchFunction batchOf(PointFunction f, int threads = 1, Recorder* recorder = nullptr) {
  return [f = std::move(f), threads, recorder](const std::vector<Point>& points) {
    if (recorder) recorder->batches.push_back(points);
    std::vector<PointValues> out(points.size());
    const auto errors = parallelFor(points.size(), threads, [&](std::size_t k) { out[k] = f(points[k]); });
    for (const std::string& e : errors)
      if (!e.empty()) throw std::runtime_error(e);
    return out;
  };
}

PointValues values(std::vector<double> objectives, std::vector<double> constraints = {}) {
  PointValues v;
  v.ok = true;
  v.objectives = std::move(objectives);
  v.constraints = std::move(constraints);
  return v;
}

PointValues failure(std::string why) {
  PointValues v;
  v.error = std::move(why);
  return v;
}

bool converged(NlpStatus s) { return s == NlpStatus::kSolved || s == NlpStatus::kAcceptable; }

// --- hs071 --------------------------------------------------------------------------------------

NlpProblem hs071(int threads = 1, Recorder* recorder = nullptr) {
  NlpProblem p;
  const double start[] = {1.0, 5.0, 5.0, 1.0};
  for (int i = 0; i < 4; ++i) {
    std::string name = "x";  // appended: g++ 12 warns falsely (-Wrestrict) on "x" + std::string
    name += std::to_string(i + 1);
    p.variables.push_back({name, 1.0, 5.0, start[i]});
  }
  p.constraints = {{"product", 25.0, kInf}, {"sum_of_squares", 40.0, 40.0}};
  p.evaluate = batchOf(
      [](const Point& x) {
        return values({x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]},
                      {x[0] * x[1] * x[2] * x[3], x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]});
      },
      threads, recorder);
  return p;
}

TEST(Nlp, Hs071ReachesTheKnownOptimum) {
  // Ipopt's hs071 example, optimum from its header comment.
  const Point kOptimum = {1.00000000, 4.74299963, 3.82114998, 1.37940829};
  constexpr double kObjective = 17.0140173;
  // The published optimum is rounded to 8 decimals (f* to 7); we reach it to ~1e-8.
  constexpr double kXTolerance = 1e-7;
  constexpr double kObjectiveTolerance = 1e-7;
  // Ipopt's constr_viol_tol is 1e-6 by our default.
  constexpr double kConstraintTolerance = 1e-6;
  const NlpResult r = minimise(hs071(), NlpOptions{});
  ASSERT_EQ(r.status, NlpStatus::kSolved) << r.message;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], kOptimum[i], kXTolerance) << i;
  EXPECT_NEAR(r.objective, kObjective, kObjectiveTolerance);
  EXPECT_GE(r.constraints[0], 25.0 - kConstraintTolerance);
  EXPECT_NEAR(r.constraints[1], 40.0, kConstraintTolerance);
  EXPECT_TRUE(r.feasible);
  EXPECT_GT(r.iterations, 0);
  EXPECT_EQ(r.x[0], 1.0) << "x1 sits on its lower bound and is snapped exactly onto it";
}

// --- Rosenbrock ---------------------------------------------------------------------------------

NlpProblem rosenbrock(double x1_upper, Recorder* recorder = nullptr) {
  NlpProblem p;
  p.variables = {{"x1", -1.5, x1_upper, -1.2}, {"x2", -0.5, 2.0, 1.0}};
  p.evaluate = batchOf(
      [](const Point& x) {
        const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
        return values({a * a + 100.0 * b * b});
      },
      1, recorder);
  return p;
}

NlpOptions longRun() {
  NlpOptions o;
  o.max_iterations = 500;  // L-BFGS on the banana valley needs more than the default 100
  return o;
}

TEST(Nlp, BoundedRosenbrockReachesItsMinimum) {
  // The valley floor is flat (curvature ~1 along it, ~1e3 across): tol 1e-7 leaves x ~5e-7 off.
  constexpr double kXTolerance = 5e-6;
  const NlpResult r = minimise(rosenbrock(2.0), longRun());
  ASSERT_TRUE(converged(r.status)) << r.message;
  EXPECT_NEAR(r.x[0], 1.0, kXTolerance);
  EXPECT_NEAR(r.x[1], 1.0, kXTolerance);
}

TEST(Nlp, RosenbrockWithActiveBoundEndsExactlyOnIt) {
  // With x1 <= 0.5 the valley floor x2 = x1^2 ends at (0.5, 0.25).
  constexpr double kX2Tolerance = 1e-6;  // x2 is interior: tol-limited
  const NlpResult r = minimise(rosenbrock(0.5), longRun());
  ASSERT_TRUE(converged(r.status)) << r.message;
  EXPECT_EQ(r.x[0], 0.5);
  EXPECT_NEAR(r.x[1], 0.25, kX2Tolerance);
}

TEST(Nlp, NoPointIsEverOutsideTheBounds) {
  Recorder rec;
  NlpProblem p = rosenbrock(0.5, &rec);
  p.variables[0].start = 0.5;   // start on the upper bound of x1
  p.variables[1].start = -0.5;  // and the lower bound of x2
  const NlpResult r = minimise(p, longRun());
  ASSERT_TRUE(converged(r.status)) << r.message;
  ASSERT_GT(rec.points(), 0u);
  for (const auto& batch : rec.batches)
    for (const Point& x : batch)
      for (std::size_t j = 0; j < x.size(); ++j) {
        EXPECT_GE(x[j], p.variables[j].lower);
        EXPECT_LE(x[j], p.variables[j].upper);
      }
  EXPECT_EQ(static_cast<std::size_t>(r.evaluations), rec.points()) << "every point is counted";
}

TEST(Nlp, ValuesAtOnePointAreEvaluatedOnce) {
  Recorder rec;
  const NlpResult r = minimise(hs071(1, &rec), NlpOptions{});
  ASSERT_EQ(r.status, NlpStatus::kSolved) << r.message;
  EXPECT_EQ(static_cast<std::size_t>(r.evaluations), rec.points());
  // Ipopt asks for f and g at a point before their derivatives, so every derivative batch finds
  // the centre cached and holds exactly the 2n perturbed points.
  std::set<Point> centres;
  for (const auto& batch : rec.batches) {
    if (batch.size() == 1) {
      EXPECT_TRUE(centres.insert(batch[0]).second) << "a point evaluated twice";
    } else {
      EXPECT_EQ(batch.size(), 8u);
    }
  }
}

// --- aggregation over scenarios ---------------------------------------------------------------

// Two paraboloids of equal curvature centred on (1, 2) and (-1, 0).
NlpProblem twoScenarios(Aggregation aggregation, std::vector<double> weights = {}) {
  NlpProblem p;
  p.variables = {{"x", -3.0, 3.0, 2.5}, {"y", -3.0, 3.0, -2.0}};
  p.scenarios = 2;
  p.aggregation = aggregation;
  p.weights = std::move(weights);
  p.evaluate = batchOf([](const Point& v) {
    const double f1 = (v[0] - 1) * (v[0] - 1) + (v[1] - 2) * (v[1] - 2);
    const double f2 = (v[0] + 1) * (v[0] + 1) + v[1] * v[1];
    return values({f1, f2});
  });
  return p;
}

TEST(Nlp, WorstCaseFindsTheMinimaxPoint) {
  // Minimax of two equal isotropic paraboloids: the midpoint of the centres, (0, 1), f = 2.
  constexpr double kXTolerance = 1e-8;  // the epigraph makes it smooth: solved well below tol (~1e-10)
  constexpr double kObjectiveTolerance = 1e-8;
  const NlpResult r = minimise(twoScenarios(Aggregation::kWorstCase), NlpOptions{});
  ASSERT_TRUE(converged(r.status)) << r.message;
  EXPECT_NEAR(r.x[0], 0.0, kXTolerance);
  EXPECT_NEAR(r.x[1], 1.0, kXTolerance);
  EXPECT_NEAR(r.objective, 2.0, kObjectiveTolerance);
  ASSERT_EQ(r.objectives.size(), 2u);
  EXPECT_NEAR(r.objectives[0], 2.0, kObjectiveTolerance);
  EXPECT_NEAR(r.objectives[1], 2.0, kObjectiveTolerance);
  EXPECT_EQ(r.objective, std::max(r.objectives[0], r.objectives[1])) << "reported as max_k f_k, not t";
}

TEST(Nlp, WeightedMeanFindsTheWeightedOptimum) {
  // (3 f1 + f2) / 4 is least at the weighted centroid (0.5, 1.5): f1 = 0.5, f2 = 4.5, mean 1.5.
  constexpr double kXTolerance = 1e-8;          // a quadratic: L-BFGS is exact after a few steps (~1e-12)
  constexpr double kObjectiveTolerance = 1e-9;  // quadratic: second order in the x error
  const NlpResult r = minimise(twoScenarios(Aggregation::kWeightedMean, {3.0, 1.0}), NlpOptions{});
  ASSERT_TRUE(converged(r.status)) << r.message;
  EXPECT_NEAR(r.x[0], 0.5, kXTolerance);
  EXPECT_NEAR(r.x[1], 1.5, kXTolerance);
  EXPECT_NEAR(r.objective, 1.5, kObjectiveTolerance);
}

// --- progress and cancellation --------------------------------------------------------------

TEST(Nlp, ProgressCallbackCancels) {
  constexpr int kCancelAtCall = 3;
  int calls = 0;
  NlpOptions o = longRun();
  o.progress = [&](const NlpProgress& pr) {
    ++calls;
    EXPECT_EQ(pr.x.size(), 2u);
    EXPECT_GT(pr.evaluations, 0);
    return calls < kCancelAtCall;
  };
  const NlpResult r = minimise(rosenbrock(2.0), o);
  EXPECT_EQ(r.status, NlpStatus::kCancelled) << r.message;
  EXPECT_EQ(calls, kCancelAtCall) << "no callback after it returned false";
  ASSERT_EQ(r.history.size(), static_cast<std::size_t>(kCancelAtCall));
  EXPECT_EQ(r.history.back().iteration, kCancelAtCall - 1);
  EXPECT_EQ(r.per_start.size(), 1u);
  EXPECT_TRUE(r.evaluated);
}

TEST(Nlp, ProgressReportsNaturalUnitsAndEvaluationCounts) {
  // Scales six orders of magnitude apart: a stiffness in N/m next to a damping degree.
  constexpr double kStiffnessOptimum_N_per_m = 2.0e7;
  constexpr double kDampingOptimum = 0.2;
  constexpr double kRelativeTolerance = 1e-6;  // both are solved in [0, 1] scaled variables
  NlpProblem p;
  p.variables = {{"stiffness_N_per_m", 5e6, 6e7, 5e7}, {"damping_degree", 0.01, 0.5, 0.45}};
  p.evaluate = batchOf([&](const Point& x) {
    const double a = x[0] / kStiffnessOptimum_N_per_m - 1.0, b = x[1] / kDampingOptimum - 1.0;
    return values({a * a + b * b});
  });
  NlpOptions o;
  int last_evaluations = 0;
  o.progress = [&](const NlpProgress& pr) {
    EXPECT_GE(pr.x[0], 5e6);
    EXPECT_LE(pr.x[0], 6e7);
    EXPECT_GE(pr.evaluations, last_evaluations);
    last_evaluations = pr.evaluations;
    return true;
  };
  const NlpResult r = minimise(p, o);
  ASSERT_TRUE(converged(r.status)) << r.message;
  EXPECT_NEAR(r.x[0] / kStiffnessOptimum_N_per_m, 1.0, kRelativeTolerance);
  EXPECT_NEAR(r.x[1] / kDampingOptimum, 1.0, kRelativeTolerance);
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.history.back().x, r.x);
}

// --- failed evaluations -------------------------------------------------------------------------

TEST(Nlp, FailureAtTheStartIsReportedWithItsReason) {
  NlpProblem p = rosenbrock(2.0);
  p.evaluate = batchOf([](const Point&) { return failure("mesh generation failed"); });
  const NlpResult r = minimise(p, NlpOptions{});
  EXPECT_EQ(r.status, NlpStatus::kEvaluationFailed);
  EXPECT_NE(r.message.find("mesh generation failed"), std::string::npos) << r.message;
  EXPECT_FALSE(r.evaluated);
  EXPECT_EQ(r.evaluations, 1);
}

TEST(Nlp, NonFiniteValueCountsAsFailure) {
  NlpProblem p = rosenbrock(2.0);
  p.evaluate = batchOf([](const Point&) { return values({std::nan("")}); });
  const NlpResult r = minimise(p, NlpOptions{});
  EXPECT_EQ(r.status, NlpStatus::kEvaluationFailed);
  EXPECT_NE(r.message.find("objectives[0] = nan"), std::string::npos) << r.message;
}

TEST(Nlp, FailureEverywhereButTheStartIsReported) {
  NlpProblem p = rosenbrock(2.0);
  p.evaluate = batchOf([](const Point& x) {
    if (x[0] == -1.2 && x[1] == 1.0) return values({24.2});
    return failure("solver diverged");
  });
  const NlpResult r = minimise(p, NlpOptions{});
  EXPECT_EQ(r.status, NlpStatus::kEvaluationFailed) << r.message;
  EXPECT_NE(r.message.find("solver diverged"), std::string::npos) << r.message;
}

TEST(Nlp, FailedRegionIsAvoided) {
  // (x - 2)^2 + (y - 2)^2 from (0, 0); the model fails for x + y > 4.5, beyond the optimum,
  // where the solver's first long steps land.
  constexpr double kXTolerance = 1e-6;
  int failures = 0;
  NlpProblem p;
  p.variables = {{"x", 0.0, 3.0, 0.0}, {"y", 0.0, 3.0, 0.0}};
  p.evaluate = [&](const std::vector<Point>& points) {
    std::vector<PointValues> out;
    for (const Point& v : points) {
      if (v[0] + v[1] > 4.5) {
        ++failures;
        out.push_back(failure("outside the model's range"));
      } else {
        out.push_back(values({(v[0] - 2) * (v[0] - 2) + (v[1] - 2) * (v[1] - 2)}));
      }
    }
    return out;
  };
  const NlpResult r = minimise(p, NlpOptions{});
  ASSERT_TRUE(converged(r.status)) << r.message;
  EXPECT_NEAR(r.x[0], 2.0, kXTolerance);
  EXPECT_NEAR(r.x[1], 2.0, kXTolerance);
  EXPECT_GT(failures, 0) << "the test must actually exercise a failed step";
}

// --- determinism ----------------------------------------------------------------------------

TEST(Nlp, BitIdenticalForOneAndTwoThreads) {
  const NlpResult one = minimise(hs071(1), NlpOptions{});
  const NlpResult two = minimise(hs071(2), NlpOptions{});
  ASSERT_EQ(one.status, NlpStatus::kSolved);
  EXPECT_EQ(one.x, two.x);
  EXPECT_EQ(one.objective, two.objective);
  EXPECT_EQ(one.constraints, two.constraints);
  EXPECT_EQ(one.evaluations, two.evaluations);
  ASSERT_EQ(one.history.size(), two.history.size());
  for (std::size_t k = 0; k < one.history.size(); ++k) EXPECT_EQ(one.history[k].x, two.history[k].x) << k;
}

// --- multi-start ----------------------------------------------------------------------------

// (x^2 - 1)^2 + 0.3 x on [-2, 2]: local minimum at 0.960149555519, global at -1.035578714089.
NlpProblem doubleWell() {
  NlpProblem p;
  p.variables = {{"x", -2.0, 2.0, 1.0}};  // in the basin of the local minimum
  p.evaluate = batchOf([](const Point& v) { return values({(v[0] * v[0] - 1) * (v[0] * v[0] - 1) + 0.3 * v[0]}); });
  return p;
}

TEST(Nlp, MultiStartFindsTheGlobalMinimumASingleStartMisses) {
  constexpr double kLocal = 0.960149555519, kGlobal = -1.035578714089;
  constexpr double kXTolerance = 1e-6;
  const NlpResult single = minimise(doubleWell(), NlpOptions{});
  ASSERT_TRUE(converged(single.status)) << single.message;
  EXPECT_NEAR(single.x[0], kLocal, kXTolerance);

  NlpOptions o;
  o.starts = 5;
  const NlpResult multi = minimise(doubleWell(), o);
  ASSERT_TRUE(converged(multi.status)) << multi.message;
  EXPECT_NEAR(multi.x[0], kGlobal, kXTolerance);
  EXPECT_NE(multi.best_start, 0);
  ASSERT_EQ(multi.per_start.size(), 5u);
  EXPECT_EQ(multi.per_start[0].x, single.x) << "the first start is the given start point";
  int sum = 0;
  for (const NlpStartResult& s : multi.per_start) sum += s.evaluations;
  EXPECT_EQ(sum, multi.evaluations);
}

TEST(Nlp, LatinHypercubeStartsAreSeededAndStratified) {
  constexpr int kStarts = 9;
  NlpProblem p = rosenbrock(2.0);
  NlpOptions o;
  o.starts = kStarts;
  o.max_iterations = 0;  // only the start points matter here
  auto starts = [&](std::uint64_t seed) {
    o.seed = seed;
    std::vector<Point> s;
    for (const NlpStartResult& r : minimise(p, o).per_start) s.push_back(r.start);
    return s;
  };
  const auto a = starts(7), b = starts(7), c = starts(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(a[0], (Point{-1.2, 1.0}));
  for (std::size_t j = 0; j < 2; ++j) {
    const Variable& v = p.variables[j];
    std::set<int> strata;
    for (int k = 1; k < kStarts; ++k)
      strata.insert(static_cast<int>((a[k][j] - v.lower) / (v.upper - v.lower) * (kStarts - 1)));
    EXPECT_EQ(strata.size(), static_cast<std::size_t>(kStarts - 1)) << "one sample per stratum in " << v.name;
  }
}

// --- status mapping -------------------------------------------------------------------------

TEST(Nlp, InfeasibleAndIterationLimitAreReported) {
  NlpProblem p;
  p.variables = {{"x", 0.0, 1.0, 0.5}};
  p.constraints = {{"x_at_least_2", 2.0, kInf}};
  p.evaluate = batchOf([](const Point& v) { return values({v[0] * v[0]}, {v[0]}); });
  const NlpResult infeasible = minimise(p, NlpOptions{});
  EXPECT_EQ(infeasible.status, NlpStatus::kInfeasible) << infeasible.message;
  EXPECT_FALSE(infeasible.feasible);

  NlpOptions o;
  o.max_iterations = 2;
  const NlpResult limited = minimise(rosenbrock(2.0), o);
  EXPECT_EQ(limited.status, NlpStatus::kMaxIterations) << limited.message;
  EXPECT_EQ(limited.iterations, 2);
  EXPECT_EQ(toString(NlpStatus::kCancelled), "cancelled");
}

// --- validation -----------------------------------------------------------------------------

std::string rejectedField(const NlpProblem& p, const NlpOptions& o = {}) {
  try {
    minimise(p, o);
  } catch (const ValidationError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(Nlp, BadProblemsAreRejectedNamingTheField) {
  NlpProblem p = rosenbrock(2.0);
  p.variables[1].lower = 3.0;
  EXPECT_EQ(rejectedField(p), "variables[1].lower");

  p = rosenbrock(2.0);
  p.variables[0].start = std::nan("");
  EXPECT_EQ(rejectedField(p), "variables[0].start");

  p = rosenbrock(2.0);
  p.variables[0].start = 2.5;
  EXPECT_EQ(rejectedField(p), "variables[0].start");

  p = twoScenarios(Aggregation::kWeightedMean, {1.0, 2.0, 3.0});
  EXPECT_EQ(rejectedField(p), "weights.size");

  p = rosenbrock(2.0);
  p.constraints = {{"none", -kInf, kInf}};
  EXPECT_EQ(rejectedField(p), "constraints[0].lower");

  NlpOptions o;
  o.starts = 0;
  EXPECT_EQ(rejectedField(rosenbrock(2.0), o), "starts");
  o = NlpOptions{};
  o.fd_relative_step = 0.5;
  EXPECT_EQ(rejectedField(rosenbrock(2.0), o), "fd_relative_step");
}

TEST(Nlp, ModelOfTheWrongShapeIsAProgrammingError) {
  NlpProblem p = rosenbrock(2.0);
  p.evaluate = batchOf([](const Point&) { return values({1.0, 2.0}); });  // two objectives, one scenario
  EXPECT_THROW(minimise(p, NlpOptions{}), std::logic_error);
}

}  // namespace
}  // namespace wheelset::optimiser
