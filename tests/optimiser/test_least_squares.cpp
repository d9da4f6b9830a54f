// Generic least-squares identification on analytic models with seeded noise: coverage of the
// reported standard deviations, identifiability, bounds, robust losses, cancellation, failures,
// determinism across thread counts and input validation.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "gaussian_noise.hpp"
#include "wheelset/optimiser/least_squares.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {
namespace {

using Point = std::vector<double>;
using Model = std::function<double(const Point& p, double t)>;

struct Data {
  std::vector<double> t, y;
  double sigma = 1;
};

// `count` points t = dt·i of the model plus sigma-scaled Gaussian noise.
Data sample(const Model& model, const Point& truth, double sigma, std::uint64_t seed, int count = 40,
            double dt = 0.05) {
  Data d;
  d.sigma = sigma;
  Gaussian noise(seed);
  for (int i = 0; i < count; ++i) {
    d.t.push_back(dt * i);
    d.y.push_back(model(truth, d.t.back()) + sigma * noise());
  }
  return d;
}

// Weighted residuals (model - y) / sigma, points spread over `threads` with parallelFor;
// every point received is appended to `seen` when given.
ResidualBatch makeBatch(Model model, Data data, int threads = 1, std::vector<Point>* seen = nullptr) {
  return [=](const std::vector<Point>& points) {
    if (seen) seen->insert(seen->end(), points.begin(), points.end());
    std::vector<ResidualValues> out(points.size());
    parallelFor(points.size(), threads, [&](std::size_t k) {
      out[k].ok = true;
      for (std::size_t i = 0; i < data.t.size(); ++i)
        out[k].residuals.push_back((model(points[k], data.t[i]) - data.y[i]) / data.sigma);
    });
    return out;
  };
}

// y = A exp(-t/tau) + C
const Model kDecay = [](const Point& p, double t) { return p[0] * std::exp(-t / p[1]) + p[2]; };
const Point kDecayTruth{2.0, 0.5, 0.3};
constexpr double kSigma = 0.02;

LeastSquaresProblem decayProblem(const Data& data, int threads = 1) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LeastSquaresProblem p;
  p.parameters = {{"A", 1.0, -kInf, kInf}, {"tau", 1.0, 1e-3, 1e3, true}, {"C", 0.0, -kInf, kInf}};
  p.residual_count = data.t.size();
  p.evaluate = makeBatch(kDecay, data, threads);
  return p;
}

// Linearised std at the truth, sigma^2 (JᵀJ)⁻¹ with the analytic Jacobian of kDecay.
Eigen::Vector3d decayLinearisedStd(const Data& data) {
  const double a = kDecayTruth[0], tau = kDecayTruth[1];
  Eigen::MatrixXd j(static_cast<Eigen::Index>(data.t.size()), 3);
  for (Eigen::Index i = 0; i < j.rows(); ++i) {
    const double t = data.t[static_cast<std::size_t>(i)], e = std::exp(-t / tau);
    j.row(i) << e, a * t / (tau * tau) * e, 1.0;
  }
  j /= data.sigma;
  return (j.transpose() * j).inverse().diagonal().cwiseSqrt();
}

void expectNonIncreasing(const std::vector<double>& history) {
  ASSERT_FALSE(history.empty());
  for (std::size_t k = 1; k < history.size(); ++k) EXPECT_LE(history[k], history[k - 1]) << "iteration " << k;
}

void expectResidualVariance(const LeastSquaresResult& r, std::size_t m, std::size_t n) {
  // Same formula, same operands: only the last bit may differ.
  constexpr double kRelTol = 1e-14;
  const double expected = 2 * r.cost / static_cast<double>(m - n);
  EXPECT_NEAR(r.residual_variance, expected, kRelTol * expected);
}

TEST(LeastSquares, DecayFitCoversTruthAndStdMatchesLinearisation) {
  constexpr std::uint64_t kSeeds[] = {1, 2, 3, 4, 5};
  // P(|z| > 2.5) ≈ 1.5 % for 37 degrees of freedom: over 15 checks P(>= 2 outside) ≈ 2 %,
  // P(>= 1 outside) ≈ 20 %, so allow one; a real bias or underestimated std puts many outside.
  constexpr double kCoverageSigmas = 2.5;
  constexpr int kMaxOutside = 1;
  // Nothing correct lands 4 std off (P ≈ 3e-4 per check).
  constexpr double kHardSigmas = 4.0;
  // The covariance's shape (std / sqrt(residual variance)) is evaluated at the fit, not the
  // truth: the parameters move by ~1 std (1-3 % relative), the Jacobian by a few %.
  constexpr double kShapeTol = 0.08;
  // The reported std carries the residual-variance estimate, whose square root scatters by
  // 1/sqrt(2·37) ≈ 12 % per seed: 35 % is 3 of its sd per seed, 20 % is ~3.8 sd for a 5-seed mean.
  constexpr double kPerSeedStdTol = 0.35;
  constexpr double kMeanStdTol = 0.20;

  int outside = 0;
  Eigen::Vector3d ratio_sum = Eigen::Vector3d::Zero();
  for (const std::uint64_t seed : kSeeds) {
    const Data data = sample(kDecay, kDecayTruth, kSigma, seed);
    const LeastSquaresResult r = fitLeastSquares(decayProblem(data), {});
    ASSERT_EQ(r.status, FitStatus::kConverged) << seed << ": " << r.message;
    ASSERT_EQ(r.rank, 3u);
    const Eigen::Vector3d lin = decayLinearisedStd(data);
    const double s = std::sqrt(r.residual_variance);
    for (std::size_t i = 0; i < 3; ++i) {
      const FittedParameter& p = r.parameters[i];
      ASSERT_TRUE(p.identifiable && std::isfinite(p.std_dev)) << p.name;
      EXPECT_FALSE(p.at_bound) << p.name;
      const double z = (p.value - kDecayTruth[i]) / p.std_dev;
      EXPECT_LT(std::abs(z), kHardSigmas) << "seed " << seed << " " << p.name;
      if (std::abs(z) > kCoverageSigmas) ++outside;
      const auto k = static_cast<Eigen::Index>(i);
      EXPECT_NEAR(p.std_dev / s / lin(k), 1.0, kShapeTol) << "seed " << seed << " " << p.name;
      EXPECT_NEAR(p.std_dev / lin(k), 1.0, kPerSeedStdTol) << "seed " << seed << " " << p.name;
      ratio_sum(k) += p.std_dev / lin(k);
      EXPECT_DOUBLE_EQ(r.correlation(k, k), 1.0);
    }
    expectNonIncreasing(r.cost_history);
    EXPECT_EQ(r.cost_history.front(), r.initial_cost);
    EXPECT_EQ(r.cost_history.back(), r.cost);
    expectResidualVariance(r, 40, 3);
    ASSERT_EQ(r.residuals.size(), 40u);
    constexpr double kSumRelTol = 1e-12;  // no loss: cost is 1/2 sum r², summed in another order
    double half_sum_sq = 0;
    for (const double v : r.residuals) half_sum_sq += 0.5 * v * v;
    EXPECT_NEAR(half_sum_sq, r.cost, kSumRelTol * r.cost);
    EXPECT_GT(r.evaluations, 0);
    EXPECT_LT(r.evaluation_batches, r.evaluations);  // FD points arrive together
  }
  EXPECT_LE(outside, kMaxOutside);
  for (Eigen::Index k = 0; k < 3; ++k)
    EXPECT_NEAR(ratio_sum(k) / std::size(kSeeds), 1.0, kMeanStdTol) << "parameter " << k;
}

TEST(LeastSquares, StdDoesNotDependOnTheCallersSigma) {
  // Residuals weighted with half the true sigma: the unscaled covariance is 4x too small, the
  // residual variance 4x too large, and the reported std (their product) is unchanged.
  const Data data = sample(kDecay, kDecayTruth, kSigma, 3);
  Data misweighted = data;
  misweighted.sigma = kSigma / 2;
  const LeastSquaresResult a = fitLeastSquares(decayProblem(data), {});
  const LeastSquaresResult b = fitLeastSquares(decayProblem(misweighted), {});
  ASSERT_EQ(a.status, FitStatus::kConverged);
  ASSERT_EQ(b.status, FitStatus::kConverged);
  // LM with Jacobi scaling takes the same steps for residuals scaled by 2, up to rounding
  // (seen: ~1e-11 relative).
  constexpr double kSameFitRelTol = 1e-8;
  EXPECT_NEAR(b.residual_variance / a.residual_variance, 4.0, 4 * kSameFitRelTol);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.parameters[i].value, a.parameters[i].value, kSameFitRelTol * a.parameters[i].std_dev);
    EXPECT_NEAR(b.parameters[i].std_dev / a.parameters[i].std_dev, 1.0, kSameFitRelTol);
  }
}

TEST(LeastSquares, UnseenParametersAreReportedNotIdentifiable) {
  // y = A·B exp(-t/tau) + C: only A·B is seen; D does not enter at all.
  const Model model = [](const Point& p, double t) { return p[0] * p[1] * std::exp(-t / p[2]) + p[3]; };
  const Point truth{4.0, 0.5, 0.5, 0.3, 1.0};
  const Data data = sample(model, truth, kSigma, 7);
  LeastSquaresProblem problem;
  problem.parameters = {{"A", 1.5, 0.01, 100, true}, {"B", 1.0, 0.01, 100, true}, {"tau", 1.0, 1e-3, 1e3, true},
                        {"C", 0.0, -10, 10}, {"D", 1.0, -10, 10}};
  problem.residual_count = data.t.size();
  problem.evaluate = makeBatch(model, data);
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
  EXPECT_EQ(r.rank, 3u);
  for (const std::size_t i : {0u, 1u, 4u}) {
    EXPECT_FALSE(r.parameters[i].identifiable) << r.parameters[i].name;
    EXPECT_TRUE(std::isnan(r.parameters[i].std_dev)) << r.parameters[i].name;
    for (Eigen::Index j = 0; j < 5; ++j) EXPECT_TRUE(std::isnan(r.correlation(static_cast<Eigen::Index>(i), j)));
  }
  // The identifiable ones: correct, with the std of the reduced model in (P = A·B, tau, C).
  const Eigen::Vector3d lin = [&] {
    Eigen::MatrixXd j(40, 3);
    for (Eigen::Index i = 0; i < 40; ++i) {
      const double t = data.t[static_cast<std::size_t>(i)], e = std::exp(-t / truth[2]);
      j.row(i) << e, truth[0] * truth[1] * t / (truth[2] * truth[2]) * e, 1.0;
    }
    j /= kSigma;
    return Eigen::Vector3d((j.transpose() * j).inverse().diagonal().cwiseSqrt());
  }();
  // One seed: 4 std is far beyond noise (P ≈ 3e-4); shape tolerance as in the coverage test.
  constexpr double kHardSigmas = 4.0;
  constexpr double kShapeTol = 0.08;
  const double s = std::sqrt(r.residual_variance);
  for (const std::size_t i : {2u, 3u}) {
    const FittedParameter& p = r.parameters[i];
    ASSERT_TRUE(p.identifiable) << p.name;
    EXPECT_LT(std::abs(p.value - truth[i]) / p.std_dev, kHardSigmas) << p.name;
    EXPECT_NEAR(p.std_dev / s / lin(static_cast<Eigen::Index>(i - 1)), 1.0, kShapeTol) << p.name;
  }
  EXPECT_LT(std::abs(r.parameters[0].value * r.parameters[1].value - truth[0] * truth[1]), kHardSigmas * lin(0));
  EXPECT_EQ(r.parameters[4].value, truth[4]);  // never moved: no gradient
}

// y = g / sqrt(1 + (f / fc)^2) over 1e-1 .. 1e5 (40 points, log spaced), fc from 1 to 300.
const Model kLowPass = [](const Point& p, double f) { return p[0] / std::sqrt(1 + (f / p[1]) * (f / p[1])); };

Data lowPassData(std::uint64_t seed) {
  Data d;
  d.sigma = 0.01;
  Gaussian noise(seed);
  for (int i = 0; i < 40; ++i) {
    d.t.push_back(std::pow(10.0, -1.0 + 6.0 * i / 39.0));
    d.y.push_back(kLowPass({1.0, 300.0}, d.t.back()) + d.sigma * noise());
  }
  return d;
}

// Reported std against the analytic Jacobian at the fitted point, which checks the FD
// Jacobian (one-sided at a bound) and the delta method for the log-scale fc.
void expectLowPassStd(const LeastSquaresResult& r, const Data& data) {
  // FD truncation (h² ~ 4e-11) and round-off (ε/h ~ 4e-11) are far below this; a first-order
  // or wrongly scaled difference is off by >= 1e-6.
  constexpr double kJacobianRelTol = 1e-7;
  const double g = r.parameters[0].value, fc = r.parameters[1].value;
  Eigen::MatrixXd j(static_cast<Eigen::Index>(data.t.size()), 2);
  for (Eigen::Index i = 0; i < j.rows(); ++i) {
    const double u = data.t[static_cast<std::size_t>(i)] / fc, q = 1 + u * u;
    j.row(i) << 1 / std::sqrt(q), g * u * u / (fc * q * std::sqrt(q));
  }
  j /= data.sigma;
  const Eigen::Vector2d expected = (r.residual_variance * (j.transpose() * j).inverse()).diagonal().cwiseSqrt();
  EXPECT_NEAR(r.parameters[0].std_dev / expected(0), 1.0, kJacobianRelTol);
  EXPECT_NEAR(r.parameters[1].std_dev / expected(1), 1.0, kJacobianRelTol);
}

void expectInside(const std::vector<Point>& seen, const LeastSquaresProblem& problem) {
  ASSERT_FALSE(seen.empty());
  for (const Point& p : seen)
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_GE(p[i], problem.parameters[i].lower) << problem.parameters[i].name;
      ASSERT_LE(p[i], problem.parameters[i].upper) << problem.parameters[i].name;
    }
}

TEST(LeastSquares, LogScaleParameterAcrossDecadesConverges) {
  const Data data = lowPassData(3);
  std::vector<Point> seen;
  LeastSquaresProblem problem;
  problem.parameters = {{"g", 0.5, 0.0, 10.0}, {"fc", 1.0, 1e-2, 1e6, true}};
  problem.residual_count = data.t.size();
  problem.evaluate = makeBatch(kLowPass, data, 1, &seen);
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.message;
  constexpr double kHardSigmas = 4.0;  // one seed: far beyond noise
  EXPECT_LT(std::abs(r.parameters[0].value - 1.0) / r.parameters[0].std_dev, kHardSigmas);
  EXPECT_LT(std::abs(r.parameters[1].value - 300.0) / r.parameters[1].std_dev, kHardSigmas);
  EXPECT_FALSE(r.parameters[1].at_bound);
  expectInside(seen, problem);
  expectLowPassStd(r, data);
  expectNonIncreasing(r.cost_history);
}

TEST(LeastSquares, OptimumBeyondBoundEndsAtBoundWithoutLeavingIt) {
  const Data data = lowPassData(4);
  std::vector<Point> seen;
  LeastSquaresProblem problem;
  constexpr double kGainUpper = 0.9;  // the truth (1.0) lies beyond it
  problem.parameters = {{"g", 0.5, 0.0, kGainUpper}, {"fc", 1.0, 1e-2, 1e6, true}};
  problem.residual_count = data.t.size();
  problem.evaluate = makeBatch(kLowPass, data, 1, &seen);
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  ASSERT_TRUE(r.status == FitStatus::kConverged) << r.message;
  EXPECT_TRUE(r.parameters[0].at_bound);
  EXPECT_EQ(r.parameters[0].value, kGainUpper);  // Ceres projects onto the box exactly
  EXPECT_FALSE(r.parameters[1].at_bound);
  expectInside(seen, problem);
  // The FD stencil met the bound (one-sided there), not just the final point.
  const auto at_upper = std::count_if(seen.begin(), seen.end(), [](const Point& p) { return p[0] == kGainUpper; });
  EXPECT_GT(at_upper, 2);
  expectLowPassStd(r, data);
  expectNonIncreasing(r.cost_history);
}

TEST(LeastSquares, RobustLossesResistGrossOutliers) {
  // y = a + b t with four 50-sigma outliers among 40 points.
  const Model line = [](const Point& p, double t) { return p[0] + p[1] * t; };
  const Point truth{1.0, -0.5};
  Data data = sample(line, truth, kSigma, 11);
  for (const std::size_t i : {5u, 17u, 26u, 33u}) data.y[i] += 50 * kSigma;
  Eigen::MatrixXd j(40, 2);
  for (Eigen::Index i = 0; i < 40; ++i) j.row(i) << 1.0, data.t[static_cast<std::size_t>(i)];
  j /= kSigma;
  const Eigen::Vector2d lin = (j.transpose() * j).inverse().diagonal().cwiseSqrt();
  auto error = [&](RobustLoss loss) {
    LeastSquaresProblem problem;
    problem.parameters = {{"a", 0.0, -10, 10}, {"b", 0.0, -10, 10}};
    problem.residual_count = 40;
    problem.evaluate = makeBatch(line, data);
    LeastSquaresOptions options;
    options.loss = loss;
    options.loss_scale = 1.0;  // residuals are in sigma units: bend beyond one sigma
    const LeastSquaresResult r = fitLeastSquares(problem, options);
    EXPECT_EQ(r.status, FitStatus::kConverged) << r.message;
    expectNonIncreasing(r.cost_history);
    expectResidualVariance(r, 40, 2);
    return std::hypot((r.parameters[0].value - truth[0]) / lin(0), (r.parameters[1].value - truth[1]) / lin(1));
  };
  // Without a loss the outliers pull the line ~15 linearised std away; a robust loss caps each
  // outlier's pull at ~1 sigma (Huber) or less (Cauchy): at least 5x closer, within noise.
  constexpr double kRobustGain = 5.0;
  constexpr double kWithinNoise = 4.0;
  const double plain = error(RobustLoss::kNone), huber = error(RobustLoss::kHuber), cauchy = error(RobustLoss::kCauchy);
  EXPECT_GT(plain, kRobustGain * huber) << plain << " vs " << huber;
  EXPECT_GT(plain, kRobustGain * cauchy) << plain << " vs " << cauchy;
  EXPECT_LT(huber, kWithinNoise);
  EXPECT_LT(cauchy, kWithinNoise);
}

TEST(LeastSquares, ProgressReturningFalseCancels) {
  const Data data = sample(kDecay, kDecayTruth, kSigma, 1);
  constexpr int kStopAt = 2;
  std::vector<int> seen_iterations;
  LeastSquaresOptions options;
  options.progress = [&](const FitProgress& p) {
    seen_iterations.push_back(p.iteration);
    EXPECT_EQ(p.values.size(), 3u);
    EXPECT_GT(p.evaluations, 0);
    return p.iteration < kStopAt;
  };
  const LeastSquaresResult r = fitLeastSquares(decayProblem(data), options);
  EXPECT_EQ(r.status, FitStatus::kCancelled) << r.message;
  EXPECT_EQ(r.iterations, kStopAt);
  EXPECT_EQ(seen_iterations, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(r.cost_history.size(), 3u);
  EXPECT_EQ(toString(r.status), "cancelled");
}

TEST(LeastSquares, IterationLimitIsReported) {
  const Data data = sample(kDecay, kDecayTruth, kSigma, 1);
  LeastSquaresOptions options;
  options.max_iterations = 1;  // the decay fit needs ~6 from this start
  const LeastSquaresResult r = fitLeastSquares(decayProblem(data), options);
  EXPECT_EQ(r.status, FitStatus::kMaxIterations) << r.message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_LT(r.cost, r.initial_cost);
  EXPECT_EQ(toString(r.status), "max_iterations");
}

TEST(LeastSquares, FailureAtTheStartIsReportedWithTheReason) {
  const Data data = sample(kDecay, kDecayTruth, kSigma, 1);
  LeastSquaresProblem problem = decayProblem(data);
  const ResidualBatch inner = problem.evaluate;
  problem.evaluate = [inner](const std::vector<Point>& points) {
    auto out = inner(points);
    for (std::size_t k = 0; k < points.size(); ++k)
      if (points[k][0] < 1.5) out[k] = {false, "model diverged", {}};
    return out;
  };
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  EXPECT_EQ(r.status, FitStatus::kEvaluationFailed);
  EXPECT_NE(r.message.find("start"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("model diverged"), std::string::npos) << r.message;
  EXPECT_EQ(r.evaluations, 1);
}

TEST(LeastSquares, FailedPointOnTheWayShrinksTheStepInstead) {
  // The third batch (after the start and its Jacobian: the first trial step) fails entirely:
  // Ceres must treat it as a bad step, shrink the trust region and carry on.
  const Data data = sample(kDecay, kDecayTruth, kSigma, 2);
  LeastSquaresProblem problem = decayProblem(data);
  const ResidualBatch inner = problem.evaluate;
  int batches = 0;
  Point failed;
  problem.evaluate = [&, inner](const std::vector<Point>& points) {
    auto out = inner(points);
    if (++batches == 3) {
      failed = points[0];
      for (auto& v : out) v = {false, "solver did not converge", {}};
    }
    return out;
  };
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  EXPECT_EQ(r.status, FitStatus::kConverged) << r.message;
  ASSERT_GT(batches, 3);
  EXPECT_NE(failed, (Point{1.0, 1.0, 0.0}));  // a trial point, not the start
  expectNonIncreasing(r.cost_history);
  constexpr double kHardSigmas = 4.0;  // one seed: far beyond noise
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(r.parameters[i].value - kDecayTruth[i]) / r.parameters[i].std_dev, kHardSigmas);
}

TEST(LeastSquares, BitIdenticalForOneAndTwoThreads) {
  const Data data = sample(kDecay, kDecayTruth, kSigma, 5);
  const LeastSquaresResult a = fitLeastSquares(decayProblem(data, 1), {});
  const LeastSquaresResult b = fitLeastSquares(decayProblem(data, 2), {});
  ASSERT_EQ(a.status, FitStatus::kConverged);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.parameters[i].value, b.parameters[i].value);
    EXPECT_EQ(a.parameters[i].std_dev, b.parameters[i].std_dev);
  }
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.residuals, b.residuals);
  EXPECT_EQ(a.cost_history, b.cost_history);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.singular_values, b.singular_values);
}

TEST(LeastSquares, FewerResidualsThanParametersLeavesVarianceUndefined) {
  LeastSquaresProblem problem;
  problem.parameters = {{"a", 1.0, -10, 10}, {"b", 1.0, -10, 10}};
  problem.residual_count = 2;
  problem.evaluate = [](const std::vector<Point>& points) {
    std::vector<ResidualValues> out;
    for (const Point& p : points) out.push_back({true, "", {p[0] - 2, p[1] + 1}});
    return out;
  };
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  EXPECT_EQ(r.status, FitStatus::kConverged) << r.message;
  EXPECT_TRUE(std::isnan(r.residual_variance));
  EXPECT_TRUE(std::isnan(r.parameters[0].std_dev));
  EXPECT_TRUE(r.parameters[0].identifiable);
  EXPECT_NE(r.message.find("m <= n"), std::string::npos) << r.message;
  constexpr double kSolvedTol = 1e-8;  // a linear problem solved in one LM step
  EXPECT_NEAR(r.parameters[0].value, 2.0, kSolvedTol);
  EXPECT_NEAR(r.parameters[1].value, -1.0, kSolvedTol);
}

template <class F>
void expectField(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no ValidationError for " << field;
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(LeastSquares, BadInputIsRejectedNamingTheField) {
  const Data data = sample(kDecay, kDecayTruth, kSigma, 1);
  const LeastSquaresProblem good = decayProblem(data);
  auto fitWith = [&](auto edit) {
    return [=] {
      LeastSquaresProblem p = good;
      LeastSquaresOptions o;
      edit(p, o);
      fitLeastSquares(p, o);
    };
  };
  using P = LeastSquaresProblem;
  using O = LeastSquaresOptions;
  expectField(fitWith([](P& p, O&) { p.parameters[1].lower = 0; }), "parameters[1].lower");
  expectField(fitWith([](P& p, O&) { p.parameters[2].lower = 5, p.parameters[2].upper = 1; }), "parameters[2].lower");
  expectField(fitWith([](P& p, O&) { p.parameters[0].start = std::nan(""); }), "parameters[0].start");
  expectField(fitWith([](P& p, O&) { p.parameters[1].start = 1e4; }), "parameters[1].start");
  expectField(fitWith([](P& p, O&) { p.parameters[2].name = p.parameters[0].name; }), "parameters[2].name");
  expectField(fitWith([](P& p, O&) { p.residual_count = 0; }), "residual_count");
  expectField(fitWith([](P& p, O&) { p.residual_names = {"only one"}; }), "residual_names.size()");
  expectField(fitWith([](P& p, O&) { p.evaluate = nullptr; }), "evaluate");
  expectField(fitWith([](P&, O& o) { o.loss_scale = 0; }), "loss_scale");
  expectField(fitWith([](P&, O& o) { o.max_iterations = 0; }), "max_iterations");
  expectField(fitWith([](P&, O& o) { o.fd_relative_step = 0; }), "fd_relative_step");
  expectField(fitWith([](P&, O& o) { o.identifiability_threshold = 1; }), "identifiability_threshold");
  // Contract errors of the caller's batch: an error, not a crash.
  expectField(fitWith([](P& p, O&) { p.residual_count = 39; }), "evaluate(points)[0].residuals.size()");
  expectField(fitWith([](P& p, O&) {
                p.evaluate = [](const std::vector<Point>&) { return std::vector<ResidualValues>{}; };
              }),
              "evaluate(points).size()");
  EXPECT_THROW(fitWith([](P& p, O&) {
                 p.evaluate = [](const std::vector<Point>&) -> std::vector<ResidualValues> {
                   throw std::runtime_error("model crashed");
                 };
               })(),
               std::runtime_error);
}

TEST(LeastSquares, NonFiniteResidualIsAFailedEvaluation) {
  const Data data = sample(kDecay, kDecayTruth, kSigma, 1);
  LeastSquaresProblem problem = decayProblem(data);
  problem.evaluate = [](const std::vector<Point>& points) {
    return std::vector<ResidualValues>(points.size(), {true, "", std::vector<double>(40, std::nan(""))});
  };
  const LeastSquaresResult r = fitLeastSquares(problem, {});
  EXPECT_EQ(r.status, FitStatus::kEvaluationFailed);
  EXPECT_NE(r.message.find("not finite"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace wheelset::optimiser
