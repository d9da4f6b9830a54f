#pragma once
// Periodic orbits by multiple shooting, and their continuation in the primary parameter.
//
// A cycle of period T is m segments x_k -> phi(x_k, T/m, p) = x_{k+1} (x_m = x_0), each
// integrated by fixed-step RK4 together with its variational equations Phi' = (df/dx) Phi:
// RK4 applied to the variational system is the exact derivative of the RK4 map, so Newton's
// method converges quadratically on the discrete problem and the monodromy matrix
// M = Phi_{m-1} ... Phi_0 gives the Floquet multipliers. The phase condition is Poincaré's:
// f(x̂_0)·(x_0 - x̂_0) = 0 against the previous point of the branch. The parameter's column
// comes from central differences of the segments' flows.
// Along a branch: folds of cycles (the tangent's parameter component changes sign: a second
// multiplier through +1), period doubling (a real multiplier through -1) and Neimark–Sacker
// points (a complex pair through the unit circle) are detected and located.

#include <complex>
#include <vector>

#include "wheelset/continuation/continuation_options.hpp"
#include "wheelset/continuation/equilibrium_continuation.hpp"

namespace wheelset::continuation {

struct ShootingOptions {
  int segments = 4;            // m >= 1
  /// RK4 steps over one period (a multiple of segments, >= 8 per segment); 0: chosen at the
  /// branch's start so that the fastest eigenvalue lambda_max of df/dx turns by at most
  /// kMaxStepPhase per step (RK4 damps an oscillation of phase wh per step by (wh)^6 / 144, which
  /// over a period misplaces a multiplier's modulus; 0.1 rad keeps that below 1e-5), at least
  /// kMinAutoSteps. A branch keeps its number of steps: the discrete problem stays one.
  int steps_per_period = 0;
  static constexpr double kMaxStepPhase = 0.1;  // rad
  static constexpr int kMinAutoSteps = 400;
  void validate(const std::string& field = "shooting") const;
};

enum class CycleEvent { kNone, kFold, kPeriodDoubling, kNeimarkSacker, kHopf };
const char* toString(CycleEvent e);

struct Cycle {
  Parameters parameters;
  double period_s = 0;
  std::vector<Vector> segment_starts;  // x_0 .. x_{m-1}; x_0 on the phase condition
  std::vector<std::complex<double>> multipliers;  // decreasing modulus, the trivial one included
  int trivial_index = -1;              // the multiplier taken as the trivial 1
  int unstable = 0;                    // non-trivial multipliers with modulus > 1
  int steps_per_period = 0;            // RK4 steps its shooting used
  bool stable() const { return unstable == 0; }
  CycleEvent event = CycleEvent::kNone;
  /// Half peak-to-peak of each state and of each output over the orbit (at every RK4 step), and
  /// the outputs' means.
  Vector state_amplitudes, output_amplitudes, output_means;
};

struct CycleBranch {
  std::vector<Cycle> cycles;
  std::vector<std::size_t> special;
  BranchEnd end = BranchEnd::kParameterBound;
};

/// Newton correction of a cycle at fixed parameters from a point x0 near the orbit and a period
/// guess (e.g. from a time simulation); the multipliers and amplitudes filled in.
Cycle correctCycle(const DynamicalSystem& s, const Vector& x0, double period_guess_s, const Parameters& p,
                   const ShootingOptions& so = {}, double tolerance = 1e-10, int max_iterations = 20);

/// The branch born at a Hopf point of an equilibrium branch (branch switching: the first cycle
/// is the critical eigenvector's small ellipse, period 2 pi / omega).
CycleBranch continueCyclesFromHopf(const DynamicalSystem& s, const EquilibriumPoint& hopf, const ContinuationOptions& o,
                                   const ShootingOptions& so = {});
/// The branch through a corrected cycle, in o.direction.
CycleBranch continueCycles(const DynamicalSystem& s, const Cycle& start, const ContinuationOptions& o,
                           const ShootingOptions& so = {});

/// The orbit of a cycle sampled at every RK4 step of its shooting: times (s) and states.
struct OrbitSamples {
  std::vector<double> time_s;
  std::vector<Vector> states;
};
OrbitSamples sampleOrbit(const DynamicalSystem& s, const Cycle& c);

}  // namespace wheelset::continuation
