#pragma once
// Time integrators, separate from the physics: a system is any callable f(t, y) -> dy/dt on an
// Eigen vector type; integrators change only the state.
//  - rk4Step: classical fixed-step Runge–Kutta (4th order). Used where results feed finite
//    differences or are compared on a fixed sampling grid (forced response).
//  - DormandPrince45: the embedded 5(4) pair with error control (free motion), reporting every
//    accepted step with its end derivatives for cubic Hermite dense output.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/scalar_root.hpp"

namespace wheelset {

template <class State, class System>
State rk4Step(const System& f, double t, const State& y, double h) {
  const State k1 = f(t, y);
  const State k2 = f(t + 0.5 * h, State(y + 0.5 * h * k1));
  const State k3 = f(t + 0.5 * h, State(y + 0.5 * h * k2));
  const State k4 = f(t + h, State(y + h * k3));
  return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// The same step with the first stage k1 = f(t, y) given: a caller that evaluates f at the end
/// of every step anyway (for its outputs) passes that value as the next step's k1, so a step
/// costs three new evaluations instead of four. The arithmetic is rk4Step's.
template <class State, class System>
State rk4StepFromSlope(const System& f, double t, const State& y, const State& k1, double h) {
  const State k2 = f(t + 0.5 * h, State(y + 0.5 * h * k1));
  const State k3 = f(t + 0.5 * h, State(y + 0.5 * h * k2));
  const State k4 = f(t + h, State(y + h * k3));
  return y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

struct AdaptiveOptions {
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-12;
  double initial_step_s = 1e-5;
  double max_step_s = 1e-3;
  double min_step_s = 1e-12;
};

struct AdaptiveStats {
  long accepted = 0;
  long rejected = 0;
};

/// Integrates y' = f(t, y) from t0 to t1. After every accepted step, calls
/// observer(t_a, y_a, f_a, t_b, y_b, f_b). Throws std::runtime_error if the step underflows.
template <class State, class System, class Observer>
AdaptiveStats dormandPrince45(const System& f, double t0, State y, double t1, const AdaptiveOptions& o,
                              Observer&& observer) {
  // Dormand & Prince (1980) coefficients.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // Error weights: 5th-order minus embedded 4th-order solution.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  AdaptiveStats stats;
  double t = t0, h = std::min(o.initial_step_s, t1 - t0);
  State k1 = f(t, y);
  while (t < t1) {
    if ((stats.accepted + stats.rejected) % kCancellationStride == 0) checkCancelled("the Dormand-Prince integration");
    h = std::min(h, t1 - t);
    const State k2 = f(t + c2 * h, State(y + h * a21 * k1));
    const State k3 = f(t + c3 * h, State(y + h * (a31 * k1 + a32 * k2)));
    const State k4 = f(t + c4 * h, State(y + h * (a41 * k1 + a42 * k2 + a43 * k3)));
    const State k5 = f(t + c5 * h, State(y + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
    const State k6 = f(t + h, State(y + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
    const State y_new = y + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const State k7 = f(t + h, y_new);  // first-same-as-last
    const State err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double norm = 0.0;
    for (int i = 0; i < err.size(); ++i) {
      const double scale = o.absolute_tolerance + o.relative_tolerance * std::max(std::abs(y[i]), std::abs(y_new[i]));
      norm = std::max(norm, std::abs(err[i]) / scale);
    }
    // A non-finite trial (overflow in the model) is a rejected step, never an accepted one.
    if (!std::isfinite(norm)) norm = std::numeric_limits<double>::infinity();
    if (norm <= 1.0) {
      observer(t, y, k1, t + h, y_new, k7);
      t += h;
      y = y_new;
      k1 = k7;
      ++stats.accepted;
    } else {
      ++stats.rejected;
    }
    const double factor = norm == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(norm, -0.2), 0.2, 5.0);
    h = std::min(o.max_step_s, h * factor);
    if (h < o.min_step_s)
      throw ConvergenceError("Dormand-Prince 5(4) step size at t = " + std::to_string(t) + " s (error control)",
                             o.min_step_s, h, stats.accepted + stats.rejected);
  }
  return stats;
}

/// Cubic Hermite interpolation of a step (3rd order, C1 across steps), at t in [ta, tb].
template <class State>
State hermite(double ta, const State& ya, const State& fa, double tb, const State& yb, const State& fb, double t) {
  const double h = tb - ta, s = (t - ta) / h;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * ya + h10 * h * fa + h01 * yb + h11 * h * fb;
}

}  // namespace wheelset
