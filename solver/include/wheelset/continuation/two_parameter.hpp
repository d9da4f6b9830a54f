#pragma once
// Two-parameter continuation of special points: the curve of Hopf points of the equilibria and
// the curve of folds of cycles, in (p1, p2). Each is a pseudo-arclength continuation of an
// augmented system in (state, p1, p2):
//   Hopf:            f(x, p) = 0,   Re lambda_c(df/dx) = 0       (lambda_c the critical pair)
//   fold of cycles:  shooting residual = 0, phase = 0, g = 0
// with g the bordered test function of the shooting Jacobian in (x_0.., T) (zero where a
// second multiplier is 1); the rows of the test functions by central differences.

#include <vector>

#include "wheelset/continuation/cycle_continuation.hpp"

namespace wheelset::continuation {

struct CurvePoint {
  Parameters parameters;
  double frequency_rad_s = 0;   // Hopf: omega; fold of cycles: 2 pi / T
  double period_s = 0;          // fold of cycles
  double first_lyapunov = 0;    // Hopf
  Vector state;                 // the equilibrium (Hopf) or the cycle's x_0 (fold)
  Vector output_amplitudes;     // fold of cycles
};

struct TwoParameterOptions {
  double secondary_min = 0, secondary_max = 1;  // the curve stops outside [min, max] of p2
  ContinuationOptions curve;  // steps, limits; its parameter bounds bound p1 on the curve
};

struct TwoParameterCurve {
  std::vector<CurvePoint> points;
  BranchEnd end = BranchEnd::kParameterBound;
};

/// The Hopf curve through a located Hopf point (event kHopf), both directions in p2 joined.
TwoParameterCurve continueHopfCurve(const DynamicalSystem& s, const EquilibriumPoint& hopf,
                                    const TwoParameterOptions& o);
/// The fold-of-cycles curve through a located fold of cycles (event kFold). A side that turns in
/// p2 with small cycles (a tenth of the curve's largest) has arrived at a Bautin point on the
/// Hopf curve and ends there (BranchEnd::kAtEquilibrium).
TwoParameterCurve continueCycleFoldCurve(const DynamicalSystem& s, const Cycle& fold, const TwoParameterOptions& o,
                                         const ShootingOptions& so = {});

/// The extended system whose solutions are the fold-of-cycles curve (continueCycleFoldCurve
/// continues it; public for its tests). Unknowns U = [x_0 .. x_{m-1}, T, p1, p2] (m n + 3);
/// equations: the shooting residual (m n), the phase condition sum_k f(x̂_k)' W_k^2 (x_k - x̂_k) = 0
/// against a reference cycle x̂ (W the arclength weights: the discrete integral phase
/// condition), and g = 0, g from the bordered system [A b; c' 0][v; g] = [0; 1] with A the
/// residual's Jacobian in (x, T), singular at a fold of cycles. The references (x̂ and the
/// bordering vectors b, c) are fixed during a correction and moved by accept().
class CycleFoldSystem {
 public:
  /// From a located fold of cycles (event kFold) with its segments; `parameter_weight`: the two
  /// parameters' arclength weight (ContinuationOptions::parameter_weight).
  CycleFoldSystem(const DynamicalSystem& s, const Cycle& fold, const ShootingOptions& so = {},
                  double parameter_weight = 1.0);
  int size() const { return n_ * m_ + 3; }
  int periodIndex() const { return n_ * m_; }
  int primaryIndex() const { return n_ * m_ + 1; }
  int secondaryIndex() const { return n_ * m_ + 2; }
  /// U at the start fold, the arclength weights (inverse typical sizes).
  const Vector& start() const { return start_; }
  const Vector& weights() const { return weights_; }
  /// [r; g] at U with the current references; when `jacobian` is given, d[r; g]/dU
  /// ((m n + 2) x (m n + 3)). Records v and w of the bordered systems (for accept()).
  Vector residual(const Vector& u, Matrix* jacobian = nullptr);
  /// The references moved to an accepted point U (its phase plane, its null vectors as the bordering vectors).
  void accept(const Vector& u);
  /// The references of the start again (the second half of a curve).
  void restart();
  CurvePoint point(const Vector& u) const;
  /// The phase-shift direction at U: [f(x_0) .. f(x_{m-1}), 0, 0, 0].
  Vector shift(const Vector& u) const;
  /// A tangent t of the curve at U (of any phase condition) made the current one's: t plus the
  /// multiple of shift(U) that satisfies the current phase condition, unit in the weighted norm.
  Vector phaseTangent(const Vector& u, const Vector& t) const;
  /// The cycle at U (its segments and period; no multipliers).
  Cycle cycle(const Vector& u) const;
  /// Its largest state amplitude in the system's scaled units.
  double scaledAmplitude(const Vector& u) const;

 private:
  Vector shooting(const Vector& u, Matrix* jacobian, bool parameter_columns) const;
  void setPhase(const Vector& u);
  double bordered(const Matrix& a, Vector* v, Vector* w) const;
  const DynamicalSystem& s_;
  int n_ = 0, m_ = 0, steps_per_segment_ = 0;
  Vector start_, weights_;
  Vector phase_point_, phase_direction_;
  Vector b_, c_, b0_, c0_;
  Vector last_v_, last_w_;
};

}  // namespace wheelset::continuation
