#pragma once
// Continuation of equilibria f(x, p) = 0 in the primary parameter by pseudo-arclength, with the
// eigenvalues of df/dx at every point, and detection and location of
//   Hopf points  (a complex pair crosses the imaginary axis), with the first Lyapunov
//                coefficient l1 (< 0 supercritical: a stable cycle is born on the unstable
//                side; > 0 subcritical: an unstable cycle exists on the stable side);
//   folds        (a real eigenvalue crosses zero: the branch turns in the parameter).

#include <complex>
#include <vector>

#include "wheelset/continuation/continuation_options.hpp"
#include "wheelset/continuation/dynamical_system.hpp"

namespace wheelset::continuation {

enum class EquilibriumEvent { kNone, kHopf, kFold };
const char* toString(EquilibriumEvent e);

struct EquilibriumPoint {
  Parameters parameters;
  Vector state;
  std::vector<std::complex<double>> eigenvalues;  // of df/dx, all of them, decreasing real part
  int unstable = 0;             // eigenvalues with a positive real part
  bool stable() const { return unstable == 0; }
  EquilibriumEvent event = EquilibriumEvent::kNone;  // a located special point
  double hopf_frequency_rad_s = 0;   // kHopf: Im of the critical pair
  double first_lyapunov = 0;         // kHopf: l1 (normalised as Kuznetsov's, <q, p> = 1)
  Vector critical_vector_re, critical_vector_im;  // kHopf: q (A q = i omega q), |q| = 1
  Vector outputs;                    // the system's outputs at the point
};

struct EquilibriumBranch {
  std::vector<EquilibriumPoint> points;       // in the order continued; special points included
  std::vector<std::size_t> special;           // indices of the located special points
  BranchEnd end = BranchEnd::kParameterBound;
};

/// Newton's method on f(x, p) = 0 from x0 at fixed parameters; ConvergenceError without
/// convergence to `tolerance` (on |dx| relative to 1 + |x|).
Vector solveEquilibrium(const DynamicalSystem& s, const Vector& x0, const Parameters& p, double tolerance = 1e-12,
                        int max_iterations = 30);

/// The branch through the equilibrium near x0 at p (corrected first), in o.direction.
EquilibriumBranch continueEquilibria(const DynamicalSystem& s, const Vector& x0, const Parameters& p,
                                     const ContinuationOptions& o);

/// The point with its eigenvalues (and outputs), without continuation.
EquilibriumPoint equilibriumPoint(const DynamicalSystem& s, const Vector& x, const Parameters& p);

/// First Lyapunov coefficient at a Hopf point (x, p) with critical pair +-i omega: Kuznetsov's
/// formula with the second and third derivatives of f from differences of the Jacobian.
double firstLyapunovCoefficient(const DynamicalSystem& s, const Vector& x, const Parameters& p, double omega,
                                Vector* q_re = nullptr, Vector* q_im = nullptr);

}  // namespace wheelset::continuation
