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
/// The fold-of-cycles curve through a located fold of cycles (event kFold).
TwoParameterCurve continueCycleFoldCurve(const DynamicalSystem& s, const Cycle& fold, const TwoParameterOptions& o,
                                         const ShootingOptions& so = {});

}  // namespace wheelset::continuation
