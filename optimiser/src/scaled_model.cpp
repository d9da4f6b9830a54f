// The model in scaled variables: checked samples, a small cache, finite-difference derivatives.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nlp_detail.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser::detail {
namespace {

// Enough to hold the trial points of a line search between two accepted iterates.
constexpr std::size_t kCachedPoints = 8;

// A variable's two stencil offsets, in steps: central, or one-sided inward near a bound.
struct Stencil {
  int a, b;
};

Stencil stencilAt(double u, double h) {
  if (u - h >= 0.0 && u + h <= 1.0) return {-1, 1};
  return u - h < 0.0 ? Stencil{1, 2} : Stencil{-1, -2};
}

// d/du from the centre value f0 and the values at offsets a, b (in steps h). A failed side is
// dropped: first order from the surviving point then.
double difference(Stencil s, double h, double f0, double fa, double fb, bool ok_a, bool ok_b) {
  if (ok_a && ok_b) {
    if (s.a == -1 && s.b == 1) return (fb - fa) / (2.0 * h);
    if (s.a == 1) return (-3.0 * f0 + 4.0 * fa - fb) / (2.0 * h);  // forward, second order
    return (3.0 * f0 - 4.0 * fa + fb) / (2.0 * h);                 // backward, second order
  }
  return ok_a ? (fa - f0) / (s.a * h) : (fb - f0) / (s.b * h);
}

double violation(const std::vector<Constraint>& constraints, const std::vector<double>& c) {
  double worst = 0.0;
  for (std::size_t i = 0; i < constraints.size(); ++i)
    worst = std::max({worst, constraints[i].lower - c[i], c[i] - constraints[i].upper});
  return worst;
}

}  // namespace

ScaledModel::ScaledModel(const NlpProblem& problem, double fd_step) : problem_(problem), fd_step_(fd_step) {
  if (problem.aggregation == Aggregation::kWeightedMean) {
    weights_ = problem.weights.empty() ? std::vector<double>(problem.scenarios, 1.0) : problem.weights;
    double sum = 0.0;
    for (double w : weights_) sum += w;
    for (double& w : weights_) w /= sum;
  }
}

std::vector<double> ScaledModel::toNatural(const std::vector<double>& u) const {
  std::vector<double> x(variables());
  for (std::size_t j = 0; j < x.size(); ++j) {
    const Variable& v = problem_.variables[j];
    // The clamp guards against rounding: no point ever leaves the bounds.
    x[j] = std::clamp(v.lower + u[j] * (v.upper - v.lower), v.lower, v.upper);
  }
  return x;
}

std::vector<double> ScaledModel::toScaled(const std::vector<double>& x) const {
  std::vector<double> u(variables());
  for (std::size_t j = 0; j < u.size(); ++j) {
    const Variable& v = problem_.variables[j];
    u[j] = (x[j] - v.lower) / (v.upper - v.lower);
  }
  return u;
}

Sample ScaledModel::check(PointValues values) const {
  Sample s;
  s.ok = values.ok;
  s.error = std::move(values.error);
  if (!s.ok) {
    if (s.error.empty()) s.error = "the model reported a failure without a reason";
    return s;
  }
  if (values.objectives.size() != problem_.scenarios || values.constraints.size() != problem_.constraints.size())
    throw std::logic_error("NlpProblem::evaluate returned " + std::to_string(values.objectives.size()) +
                           " objectives and " + std::to_string(values.constraints.size()) + " constraints; expected " +
                           std::to_string(problem_.scenarios) + " and " + std::to_string(problem_.constraints.size()));
  auto nonFinite = [&](const std::vector<double>& v, const char* what) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) {
        s.ok = false;
        s.error = indexedField(what, i) + " = " + formatValue(v[i]) + " is not finite";
        return true;
      }
    return false;
  };
  if (nonFinite(values.objectives, "objectives") || nonFinite(values.constraints, "constraints")) return s;
  s.objectives = std::move(values.objectives);
  s.constraints = std::move(values.constraints);
  if (problem_.aggregation == Aggregation::kWorstCase) {
    s.objective = *std::max_element(s.objectives.begin(), s.objectives.end());
  } else {
    s.objective = 0.0;
    for (std::size_t k = 0; k < s.objectives.size(); ++k) s.objective += weights_[k] * s.objectives[k];
  }
  s.infeasibility = violation(problem_.constraints, s.constraints);
  return s;
}

std::vector<Sample> ScaledModel::evaluateBatch(const std::vector<std::vector<double>>& u_points) {
  std::vector<std::vector<double>> points;
  points.reserve(u_points.size());
  for (const auto& u : u_points) points.push_back(toNatural(u));
  evaluations_ += static_cast<int>(points.size());
  std::vector<PointValues> values = problem_.evaluate(points);
  if (values.size() != points.size())
    throw std::logic_error("NlpProblem::evaluate returned " + std::to_string(values.size()) + " results for " +
                           std::to_string(points.size()) + " points");
  std::vector<Sample> samples;
  samples.reserve(values.size());
  for (auto& v : values) samples.push_back(check(std::move(v)));
  return samples;
}

const Sample* ScaledModel::cached(const std::vector<double>& u) const {
  for (const auto& [key, sample] : recent_)
    if (key == u) return &sample;
  return nullptr;
}

const Sample& ScaledModel::remember(const std::vector<double>& u, Sample sample) {
  if (recent_.size() == kCachedPoints) recent_.pop_front();
  recent_.emplace_back(u, std::move(sample));
  return recent_.back().second;
}

const Sample& ScaledModel::at(const std::vector<double>& u) {
  if (const Sample* s = cached(u)) return *s;
  return remember(u, std::move(evaluateBatch({u}).front()));
}

const Derivatives& ScaledModel::derivativesAt(const std::vector<double>& u) {
  if (!derivative_u_.empty() && derivative_u_ == u) return derivatives_;
  const std::size_t n = variables();
  const double h = fd_step_;
  // One batch: the centre (unless cached) and two points per variable.
  std::vector<Stencil> stencils(n);
  std::vector<std::vector<double>> batch;
  const bool need_centre = cached(u) == nullptr;
  if (need_centre) batch.push_back(u);
  for (std::size_t j = 0; j < n; ++j) {
    stencils[j] = stencilAt(u[j], h);
    for (int offset : {stencils[j].a, stencils[j].b}) {
      std::vector<double> p = u;
      p[j] = std::clamp(u[j] + offset * h, 0.0, 1.0);
      batch.push_back(std::move(p));
    }
  }
  std::vector<Sample> samples = evaluateBatch(batch);
  const std::size_t first = need_centre ? 1 : 0;
  const Sample& centre = need_centre ? remember(u, std::move(samples.front())) : *cached(u);

  derivative_u_ = u;
  Derivatives& d = derivatives_;
  d = Derivatives{};
  if (!centre.ok) {
    d.error = centre.error;
    return d;
  }
  d.objectives.assign(problem_.scenarios, std::vector<double>(n));
  d.constraints.assign(problem_.constraints.size(), std::vector<double>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const Sample& sa = samples[first + 2 * j];
    const Sample& sb = samples[first + 2 * j + 1];
    if (!sa.ok && !sb.ok) {
      d.error = "finite difference for " + problem_.variables[j].name + ": " + sa.error;
      return d;
    }
    for (std::size_t k = 0; k < d.objectives.size(); ++k)
      d.objectives[k][j] = difference(stencils[j], h, centre.objectives[k], sa.ok ? sa.objectives[k] : 0.0,
                                      sb.ok ? sb.objectives[k] : 0.0, sa.ok, sb.ok);
    for (std::size_t i = 0; i < d.constraints.size(); ++i)
      d.constraints[i][j] = difference(stencils[j], h, centre.constraints[i], sa.ok ? sa.constraints[i] : 0.0,
                                       sb.ok ? sb.constraints[i] : 0.0, sa.ok, sb.ok);
  }
  if (problem_.aggregation == Aggregation::kWeightedMean) {
    d.aggregate.assign(n, 0.0);
    for (std::size_t k = 0; k < d.objectives.size(); ++k)
      for (std::size_t j = 0; j < n; ++j) d.aggregate[j] += weights_[k] * d.objectives[k][j];
  }
  d.ok = true;
  return d;
}

}  // namespace wheelset::optimiser::detail
