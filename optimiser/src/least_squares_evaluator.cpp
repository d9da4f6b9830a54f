// Parameter spaces and the batch evaluator: centre plus 2n finite-difference points per
// Jacobian in one call of the caller's batch, never outside the bounds.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "least_squares_internal.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser::detail {

ParameterSpace::ParameterSpace(const std::vector<FitParameter>& parameters) : params_(parameters) {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    lower_.push_back(toInternal(i, params_[i].lower));
    upper_.push_back(toInternal(i, params_[i].upper));  // ln(+inf) = +inf: no bound
  }
}

double ParameterSpace::toInternal(std::size_t i, double natural) const {
  return params_[i].log_scale ? std::log(natural) : natural;
}

double ParameterSpace::toNatural(std::size_t i, double internal) const {
  const double v = params_[i].log_scale ? std::exp(internal) : internal;
  return std::clamp(v, params_[i].lower, params_[i].upper);
}

std::vector<double> ParameterSpace::toNatural(const double* internal) const {
  std::vector<double> out(size());
  for (std::size_t i = 0; i < size(); ++i) out[i] = toNatural(i, internal[i]);
  return out;
}

double ParameterSpace::unit(std::size_t i, double natural) const {
  const FitParameter& p = params_[i];
  if (p.log_scale) return 1.0;
  if (p.scale > 0) return p.scale;
  const double magnitude = std::max(std::abs(p.start), std::abs(natural));
  if (magnitude > 0) return magnitude;
  const double range = p.upper - p.lower;
  return std::isfinite(range) ? range : 1.0;
}

double ParameterSpace::naturalPerInternal(std::size_t i, double natural) const {
  return params_[i].log_scale ? natural : 1.0;
}

BatchEvaluator::BatchEvaluator(const LeastSquaresProblem& problem, const ParameterSpace& space,
                               double fd_relative_step)
    : problem_(problem), space_(space), fd_step_(fd_relative_step) {}

std::string BatchEvaluator::describe(const std::vector<double>& natural) const {
  std::ostringstream s;
  s << '(';
  for (std::size_t i = 0; i < natural.size(); ++i)
    s << (i ? ", " : "") << space_.parameter(i).name << " = " << formatValue(natural[i]);
  s << ')';
  return s.str();
}

bool BatchEvaluator::evaluate(const double* x, bool jacobian) {
  if (fatal_) return false;
  const std::size_t n = space_.size();
  if (!have_centre_ || std::memcmp(x_.data(), x, n * sizeof(double)) != 0) {
    x_.assign(x, x + n);
    have_centre_ = have_jacobian_ = false;
  }
  if (have_centre_ && !centre_ok_) return false;
  if (!jacobian) {
    if (!have_centre_) {
      std::vector<std::vector<double>> out;
      centre_ok_ = runBatch({x_}, out);
      have_centre_ = true;
      if (centre_ok_) residuals_ = std::move(out[0]);
    }
    return centre_ok_;
  }
  if (!have_jacobian_) {
    // The centre, when not cached, rides in the same batch as the FD points.
    jacobian_ok_ = computeJacobian(!have_centre_);
    have_jacobian_ = true;
  }
  return centre_ok_ && jacobian_ok_;
}

namespace {

enum class Stencil { kCentral, kForward, kBackward };

struct Difference {
  Stencil stencil;
  double h;
};

// Central when both x ± h are feasible; otherwise one-sided and second order towards the side
// with room, the step shrunk to half the room when even 2h does not fit.
Difference chooseDifference(double x, double h, double lower, double upper) {
  const double up = upper - x, down = x - lower;
  if (h <= up && h <= down) return {Stencil::kCentral, h};
  if (2 * h <= up) return {Stencil::kForward, h};
  if (2 * h <= down) return {Stencil::kBackward, h};
  return up >= down ? Difference{Stencil::kForward, up / 2} : Difference{Stencil::kBackward, down / 2};
}

}  // namespace

bool BatchEvaluator::computeJacobian(bool with_centre) {
  const std::size_t n = space_.size(), m = problem_.residual_count;
  std::vector<std::vector<double>> points;
  points.reserve(2 * n + 1);
  if (with_centre) points.push_back(x_);
  std::vector<Difference> diffs(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double lo = space_.lower(j), hi = space_.upper(j);
    const double unit = space_.parameter(j).log_scale ? 1.0 : std::max(std::abs(x_[j]), space_.unit(j, x_[j]));
    Difference d = chooseDifference(x_[j], fd_step_ * unit, lo, hi);
    const double sign = d.stencil == Stencil::kBackward ? -1.0 : 1.0;
    d.h = sign * ((x_[j] + sign * d.h) - x_[j]);  // a step the floating-point grid represents
    diffs[j] = d;
    const double second = d.stencil == Stencil::kCentral ? -1.0 : 2.0;  // x - h, or x ± 2h
    for (const double k : {1.0, second}) {
      std::vector<double> p = x_;
      p[j] = std::clamp(x_[j] + k * sign * d.h, lo, hi);  // clamp: rounding only
      points.push_back(std::move(p));
    }
  }
  std::vector<std::vector<double>> out;
  const bool ok = runBatch(points, out);
  std::size_t offset = 0;
  if (with_centre) {
    centre_ok_ = ok || !out.empty();
    have_centre_ = true;
    if (out.empty()) return false;
    residuals_ = out[0];
    offset = 1;
  }
  if (!ok) return false;
  jacobian_.resize(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const auto& f1 = out[offset + 2 * j];
    const auto& f2 = out[offset + 2 * j + 1];
    const double h = diffs[j].h;
    for (std::size_t i = 0; i < m; ++i) {
      double g = 0;
      switch (diffs[j].stencil) {
        case Stencil::kCentral: g = (f1[i] - f2[i]) / (2 * h); break;
        case Stencil::kForward: g = (-3 * residuals_[i] + 4 * f1[i] - f2[i]) / (2 * h); break;
        case Stencil::kBackward: g = (3 * residuals_[i] - 4 * f1[i] + f2[i]) / (2 * h); break;
      }
      jacobian_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = g;
    }
  }
  return true;
}

bool BatchEvaluator::runBatch(const std::vector<std::vector<double>>& points,
                              std::vector<std::vector<double>>& out) {
  out.clear();
  std::vector<std::vector<double>> natural;
  natural.reserve(points.size());
  for (const auto& p : points) natural.push_back(space_.toNatural(p.data()));
  std::vector<ResidualValues> values;
  if (cancelled_) return false;
  try {
    ++batches_;
    evaluations_ += static_cast<int>(points.size());
    values = problem_.evaluate(natural);
    require(values.size() == points.size(), "evaluate(points).size()", static_cast<double>(values.size()),
            "one result per point (= " + std::to_string(points.size()) + ")");
    for (std::size_t k = 0; k < values.size(); ++k)
      if (values[k].ok)
        require(values[k].residuals.size() == problem_.residual_count,
                indexedField("evaluate(points)", k) + ".residuals.size()",
                static_cast<double>(values[k].residuals.size()),
                "residual_count (= " + std::to_string(problem_.residual_count) + ") for an ok result");
  } catch (const CancelledError&) {
    cancelled_ = true;  // not fatal: the fit ends cancelled with its current point
    return false;
  } catch (...) {
    setFatal(std::current_exception());
    return false;
  }
  // `out` holds the leading run of successful points, so a failed FD batch still yields the
  // centre when it came first.
  for (std::size_t k = 0; k < values.size(); ++k) {
    ResidualValues& v = values[k];
    if (v.ok) {
      for (std::size_t i = 0; i < v.residuals.size() && v.ok; ++i)
        if (!std::isfinite(v.residuals[i])) {
          const std::string name = problem_.residual_names.empty() ? "" : " (" + problem_.residual_names[i] + ")";
          v.ok = false;
          v.error = indexedField("residual", i) + name + " = " + formatValue(v.residuals[i]) + " is not finite";
        }
    }
    if (!v.ok) {
      last_failure_ = "evaluation failed at " + describe(natural[k]) + ": " +
                      (v.error.empty() ? std::string("no reason given") : v.error);
      return false;
    }
    out.push_back(std::move(v.residuals));
  }
  return true;
}

}  // namespace wheelset::optimiser::detail
