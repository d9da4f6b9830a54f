// The continuation library on the drive (case/bifurcation.hpp, continuation/*.hpp), each result
// against a route that does not go through it:
//   cycles      every sampled stable cycle of the zeta_a branch at the reference descending
//               regime (kappa 2, dry mu_s 0.29585), and the undamped drive's rebound stick-slip
//               cycle, against a Dormand-Prince 5(4) simulation from the cycle's x_0 at tight
//               tolerances over many periods: period (upward crossings) and traction amplitude;
//   Hopf point  the zeta_a Hopf point against the eigenvalue sweep of `wheelset hopf`
//               (hopfDiagram), l1 < 0 and the stable cycles on the side zeta < zeta_H;
//   undamped    mu_s 0.25: the two coexisting stable cycles (torsion and rebound stick-slip)
//               from free motions, and the rebound branch in zeta_y: its Hopf point, unstable
//               cycles down to two Neimark-Sacker points, stable below, the points against
//               AUTO-07p's (an independent code: tests/support/auto07p, its torus points);
//   subcritical kappa 5: l1 > 0, the fold of cycles above the Hopf point, the unstable and the
//               stable cycles on either side of it, and the coexistence margin's sign;
//   fold curve  the fold-of-cycles system in (zeta_y, kappa): its Jacobian against central
//               differences of its residual, column by column, its tangent carried across a
//               move of its references; the curve from kappa 5 to 4.2 through the folds of the
//               one-parameter branches;
//   equilibria  the continued regime in the static friction against resolveOperatingPoint;
//   cancelling  a cancelled token stops a cycle continuation.
// Expected values are measured here by other routes or come from AUTO-07p, never the library's
// own output.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "fold_system_differences.hpp"
#include "wheelset/case/bifurcation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/continuation/cycle_continuation.hpp"
#include "wheelset/continuation/drive_system.hpp"
#include "wheelset/continuation/two_parameter.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/drive/stationary_regime.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/integrators.hpp"

namespace wheelset {
namespace {

using continuation::BranchEnd;
using continuation::Cycle;
using continuation::CycleBranch;
using continuation::CycleEvent;
using continuation::DriveSystem;
using continuation::EquilibriumEvent;
using continuation::EquilibriumPoint;
using continuation::Matrix;
using continuation::Parameters;
using continuation::Vector;

// ---------------------------------------------------------------------------------------------
// The cases.

// The reference descending regime: kappa 2 on the dry rail's nominal static friction.
AnalysisCase referenceCase() {
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = 2.0;
  c.static_friction = staticFrictionForNominalAdhesionLimit(RailCondition::kDry);
  return c;
}

// The undamped drive at mu_s 0.25, kappa 2 (two coexisting stable cycles at zero damping).
AnalysisCase undampedCase() {
  AnalysisCase c = referenceCase();
  c.static_friction = 0.25;
  c.drive_undamped = true;
  return c;
}

// The damped drive at mu_s 0.25, kappa 5: the guidance Hopf point subcritical.
AnalysisCase subcriticalCase() {
  AnalysisCase c = referenceCase();
  c.creepage_ratio = 5.0;
  return c;
}

OperatingPointResult operatingPoint(const AnalysisCase& c) {
  const ParameterTable t = parameterTable(c);
  return resolveOperatingPoint(c, caseDriveBase(c, t, caseWheelset(c, t)));
}

DriveModel::State<double> toState(const Vector& x) {
  DriveModel::State<double> y;
  for (int k = 0; k < DriveModel::kStates; ++k) y[k] = x[k];
  return y;
}

// A request for the first Hopf point's cycle branch in `parameter` from `from` towards `to`, its
// steps up to 0.5 scaled units (few cycles, quick).
BifurcationRequest cycleRequest(const std::string& parameter, double from, double to, int max_points) {
  BifurcationRequest r;
  r.parameter = parameter;
  r.from = from;
  r.to = to;
  r.max_cycle_branches = 1;
  r.cycles.max_points = max_points;
  r.cycles.max_step = 0.5;
  return r;
}

// ---------------------------------------------------------------------------------------------
// The independent time simulation of a cycle.

struct SimulatedCycle {
  double period_s = 0;
  double traction_amplitude_n = 0;
  int crossings = 0;
};

// Dormand-Prince 5(4) (as drive_free_motion.cpp uses it, tighter) from the cycle's x_0 over
// `periods` of its period: the period from the upward crossings of the state with the largest
// scaled amplitude through its orbit mean (located on the steps' cubic Hermite interpolant by
// bisection), the traction amplitude as half the peak-to-peak of the force sampled kSubsteps
// times in every step.
SimulatedCycle simulateCycle(const DriveSystem& sys, const Cycle& cycle, int periods) {
  const auto model = sys.model(cycle.parameters);
  const DriveModel& m = *model;
  const double q0 = m.staticLoad();
  using State = DriveModel::State<double>;
  const auto f = [&](double, const State& y) { return m.derivative<double>(y, q0, q0); };
  const Vector scale = sys.stateScale(cycle.parameters);
  int k = 0;
  for (int i = 1; i < DriveModel::kStates; ++i)
    if (cycle.state_amplitudes[i] / scale[i] > cycle.state_amplitudes[k] / scale[k]) k = i;
  const continuation::OrbitSamples orbit = continuation::sampleOrbit(sys, cycle);
  double level = 0;
  for (const auto& x : orbit.states) level += x[k];
  level /= static_cast<double>(orbit.states.size());

  AdaptiveOptions o;
  o.relative_tolerance = 1e-11;  // the period and amplitude to ~1e-8, far inside the 1e-3 bound
  o.absolute_tolerance = 1e-16;  // below the rebound's 1e-3 m x 1e-11
  o.initial_step_s = 1e-6;
  o.max_step_s = cycle.period_s / 100;
  constexpr int kSubsteps = 8;
  std::vector<double> crossings;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  dormandPrince45(f, 0.0, toState(cycle.segment_starts.front()), periods * cycle.period_s, o,
                  [&](double ta, const State& ya, const State& fa, double tb, const State& yb, const State& fb) {
                    for (int i = 1; i <= kSubsteps; ++i) {
                      const double t = ta + (tb - ta) * i / kSubsteps;
                      const double force = m.outputs<double>(hermite(ta, ya, fa, tb, yb, fb, t), q0, q0).traction_force_n;
                      lo = std::min(lo, force);
                      hi = std::max(hi, force);
                    }
                    if (ya[k] < level && yb[k] >= level) {
                      double a = ta, b = tb;
                      for (int it = 0; it < 60; ++it) {
                        const double c = 0.5 * (a + b);
                        (hermite(ta, ya, fa, tb, yb, fb, c)[k] < level ? a : b) = c;
                      }
                      crossings.push_back(0.5 * (a + b));
                    }
                  });
  SimulatedCycle s;
  s.crossings = static_cast<int>(crossings.size());
  if (crossings.size() >= 2)
    s.period_s = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  s.traction_amplitude_n = 0.5 * (hi - lo);
  return s;
}

// The bound on the agreement of a continued cycle with a time simulation.
constexpr double kCycleAgreement = 1e-3;
// Periods simulated: enough crossings to average the period, few enough to stay fast.
constexpr int kSimulatedPeriods = 20;

void expectCycleMatchesSimulation(const DriveSystem& sys, const Cycle& c, const std::string& what) {
  const SimulatedCycle s = simulateCycle(sys, c, kSimulatedPeriods);
  ASSERT_GE(s.crossings, kSimulatedPeriods - 1) << what;
  const double amplitude = c.output_amplitudes[DriveSystem::kTractionForce];
  EXPECT_NEAR(s.period_s, c.period_s, kCycleAgreement * c.period_s) << what;
  EXPECT_NEAR(s.traction_amplitude_n, amplitude, kCycleAgreement * amplitude) << what;
  std::printf("  %s at %.7g: period %.9g s (simulated %.9g, %.2e), traction amplitude %.7g N (simulated %.7g, %.2e)\n",
              what.c_str(), c.parameters.primary, c.period_s, s.period_s, s.period_s / c.period_s - 1, amplitude,
              s.traction_amplitude_n, s.traction_amplitude_n / amplitude - 1);
}

// ---------------------------------------------------------------------------------------------
// The zeta_a branch at the reference, computed once.

// Cycles on the branch: a couple of dozen from the Hopf point down to zeta_a = 0.
constexpr int kBranchPoints = 40;

struct ReferenceBranch {
  BifurcationDiagram d;
  const EquilibriumPoint* hopf = nullptr;  // into d (built in place, never copied)
  const CycleBranch* cycles = nullptr;
  ReferenceBranch() {
    const BifurcationRequest r = cycleRequest("coupling_damping_degree", 0.1, 0.0, kBranchPoints);
    d = bifurcationDiagram(referenceCase(), r);
    for (std::size_t k : d.equilibria.special)
      if (d.equilibria.points[k].event == EquilibriumEvent::kHopf) {
        hopf = &d.equilibria.points[k];
        break;
      }
    if (!d.cycle_branches.empty()) cycles = &d.cycle_branches.front().branch;
  }
  ReferenceBranch(const ReferenceBranch&) = delete;
  ReferenceBranch& operator=(const ReferenceBranch&) = delete;
};

const ReferenceBranch& referenceBranch() {
  static const ReferenceBranch b;
  return b;
}

TEST(BifurcationDrive, ZetaACyclesAgreeWithTimeSimulation) {
  const ReferenceBranch& b = referenceBranch();
  ASSERT_NE(b.hopf, nullptr);
  ASSERT_NE(b.cycles, nullptr);
  const auto& cycles = b.cycles->cycles;
  std::printf("zeta_a branch: %zu cycles, end %s, last at %.6g\n", cycles.size(), continuation::toString(b.cycles->end),
              cycles.back().parameters.primary);
  ASSERT_GE(cycles.size(), 5u);
  const DriveSystem sys(caseDriveFamily(referenceCase(), "coupling_damping_degree"), "coupling_damping_degree");
  // Every cycle past the Hopf point's zero-amplitude one.
  for (std::size_t k = 1; k < cycles.size(); ++k) {
    ASSERT_TRUE(cycles[k].stable()) << "cycle " << k;
    expectCycleMatchesSimulation(sys, cycles[k], "zeta_a cycle " + std::to_string(k));
  }
}

// ---------------------------------------------------------------------------------------------
// The Hopf point in zeta_a against the sweep of `wheelset hopf`.

TEST(BifurcationDrive, ZetaAHopfPointAgreesWithEigenvalueSweep) {
  const ReferenceBranch& b = referenceBranch();
  ASSERT_NE(b.hopf, nullptr);
  const AnalysisCase c = referenceCase();
  const ParameterTable t = parameterTable(c);
  const DriveModel base = caseDriveBase(c, t, caseWheelset(c, t));
  // The sweep as hopf_report.cpp calls it, on a grid of 1e-3 around the point; its free motions
  // short (their cycles are not compared here: only the eigenvalues' crossing).
  FreeMotionOptions fm;
  fm.duration_s = 0.3;
  std::vector<double> degrees;
  constexpr double kGrid = 1e-3;
  for (int k = 0; k <= 5; ++k) degrees.push_back(0.0095 + kGrid * k);
  const HopfDiagram h = hopfDiagram(base, HopfParameter::kCoupling, degrees, *c.creepage_ratio, fm);
  ASSERT_EQ(h.crossing, "Hopf");
  // The sweep interpolates max Re(lambda) linearly between grid points z_k < z_H < z_{k+1}: its
  // error is (z_H - z_k)(z_{k+1} - z_H) |f''| / (2 |f'|), with f'' and f' from the grid's own
  // differences; twice that bounds it (on this grid: 7e-8).
  std::size_t k = 1;
  while (k + 1 < h.points.size() && h.points[k].damping_degree < h.hopf_point) ++k;
  const std::size_t i = std::clamp<std::size_t>(k, 1, h.points.size() - 2);
  const double f0 = h.points[i - 1].max_real_part, f1 = h.points[i].max_real_part, f2 = h.points[i + 1].max_real_part;
  const double slope = (f2 - f0) / (2 * kGrid), curvature = (f2 - 2 * f1 + f0) / (kGrid * kGrid);
  const double za = h.points[k - 1].damping_degree, zb = h.points[k].damping_degree;
  const double interpolation_error = (h.hopf_point - za) * (zb - h.hopf_point) * std::abs(curvature) / (2 * std::abs(slope));
  constexpr double kEstimateSafety = 2;     // the error estimate uses the grid's own differences
  constexpr double kContinuationHopf = 1e-9;  // the continuation locates it to ~1e-10 (locate_tolerance)
  const double tolerance = kEstimateSafety * interpolation_error + kContinuationHopf;
  std::printf("Hopf in zeta_a: continuation %.10g, sweep %.10g (grid %g, interpolation error bound %.3g), l1 %.4g, %.5g Hz\n",
              b.hopf->parameters.primary, h.hopf_point, kGrid, interpolation_error, b.hopf->first_lyapunov,
              b.hopf->hopf_frequency_rad_s / (2 * std::numbers::pi));
  EXPECT_NEAR(b.hopf->parameters.primary, h.hopf_point, tolerance);
  // Supercritical: l1 < 0, the cycles below the Hopf point (where the regime is unstable), stable.
  EXPECT_LT(b.hopf->first_lyapunov, 0);
  ASSERT_NE(b.cycles, nullptr);
  for (std::size_t j = 1; j < b.cycles->cycles.size(); ++j) {
    EXPECT_LT(b.cycles->cycles[j].parameters.primary, b.hopf->parameters.primary) << "cycle " << j;
    EXPECT_TRUE(b.cycles->cycles[j].stable()) << "cycle " << j;
  }
}

// ---------------------------------------------------------------------------------------------
// The undamped drive at mu_s 0.25.

// The largest non-trivial Floquet multiplier's modulus.
double largestMultiplier(const Cycle& c) {
  double largest = 0;
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    if (k != c.trivial_index) largest = std::max(largest, std::abs(c.multipliers[static_cast<std::size_t>(k)]));
  return largest;
}
// The library's resolution of the unit circle (kUnitCircle, shooting.cpp): a multiplier closer to
// it than this counts as on it; the tiny cycles next to a Hopf point, whose radial multiplier is
// 1 + O(amplitude^2), are undecided within it.
constexpr double kUnitCircleResolution = 1e-7;

// The multipliers of a stable cycle: every non-trivial one inside the unit circle.
void expectAllMultipliersInside(const Cycle& c, const std::string& what) {
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k) {
    if (k == c.trivial_index) continue;
    EXPECT_LT(std::abs(c.multipliers[static_cast<std::size_t>(k)]), 1.0) << what << " multiplier " << k;
  }
}

TEST(BifurcationDrive, UndampedDriveHasTwoCoexistingStableCycles) {
  const AnalysisCase c = undampedCase();
  const OperatingPointResult op = operatingPoint(c);
  const DriveSystem sys(caseDriveFamily(c, "guidance_damping_degree"), "guidance_damping_degree");
  const Parameters p{0.0, 0.0};
  struct Expected {
    double perturbation, frequency_hz, traction_amplitude_n;
    const char* mode;
  };
  // The free motions' own values (the brief's, measured with wheelset::freeMotion).
  for (const Expected& e : {Expected{0.01, 55.698, 187.65, "torsion"}, Expected{2.0, 19.824, 211.93e3, "rebound"}}) {
    FreeMotionOptions fm;
    fm.perturbation = e.perturbation;
    const FreeMotionResult f = freeMotion(*sys.model(p), op.regime, fm);
    ASSERT_TRUE(f.cycle.exists) << e.mode << ": " << f.cycle.state;
    EXPECT_EQ(f.cycle.mode, e.mode);
    const Cycle cyc = correctCycle(sys, continuation::toVector(f.final_state), 1.0 / f.cycle.frequency_hz, p);
    const double amplitude = cyc.output_amplitudes[DriveSystem::kTractionForce];
    std::printf("undamped %s cycle: %.6g Hz (free motion %.6g), traction amplitude %.6g N (free motion %.6g), |mu| max %.6f\n",
                e.mode, 1 / cyc.period_s, f.cycle.frequency_hz, amplitude, f.cycle.traction_amplitude_n,
                std::abs(cyc.multipliers[cyc.trivial_index == 0 ? 1 : 0]));
    // The free motion's frequency comes from a spectrum of its last window and its amplitude from
    // samples at 4000 Hz: 1e-3 relative is what they resolve.
    constexpr double kFreeMotionResolution = 1e-3;
    EXPECT_NEAR(1 / cyc.period_s, f.cycle.frequency_hz, kFreeMotionResolution * f.cycle.frequency_hz) << e.mode;
    EXPECT_NEAR(amplitude, f.cycle.traction_amplitude_n, kFreeMotionResolution * amplitude) << e.mode;
    EXPECT_NEAR(1 / cyc.period_s, e.frequency_hz, kFreeMotionResolution * e.frequency_hz) << e.mode;
    EXPECT_NEAR(amplitude, e.traction_amplitude_n, kFreeMotionResolution * e.traction_amplitude_n) << e.mode;
    EXPECT_TRUE(cyc.stable()) << e.mode;
    expectAllMultipliersInside(cyc, e.mode);
    if (std::string(e.mode) == "rebound") expectCycleMatchesSimulation(sys, cyc, "undamped rebound stick-slip cycle");
  }
}

TEST(BifurcationDrive, UndampedReboundBranchInGuidanceDamping) {
  const BifurcationRequest r = cycleRequest("guidance_damping_degree", 0.0, 0.2, 150);
  const BifurcationDiagram d = bifurcationDiagram(undampedCase(), r);
  ASSERT_FALSE(d.cycle_branches.empty());
  const auto& hopf = d.equilibria.points[static_cast<std::size_t>(d.cycle_branches.front().hopf_index)];
  const CycleBranch& b = d.cycle_branches.front().branch;
  std::printf("rebound Hopf in zeta_y: %.8g (%.6g Hz, l1 %.4g); %zu cycles, end %s\n", hopf.parameters.primary,
              hopf.hopf_frequency_rad_s / (2 * std::numbers::pi), hopf.first_lyapunov, b.cycles.size(),
              continuation::toString(b.end));
  // AUTO-07p's Hopf point of the same equilibria (HB, undamped_cycles_zeta_y.csv).
  constexpr double kAutoHopf = 0.01436197066;
  constexpr double kHopfAgainstAuto = 1e-6;  // both locate it to ~1e-10 on the same equations
  EXPECT_NEAR(hopf.parameters.primary, kAutoHopf, kHopfAgainstAuto * kAutoHopf);
  std::vector<double> ns;
  for (std::size_t k : b.special)
    if (b.cycles[k].event == CycleEvent::kNeimarkSacker) ns.push_back(b.cycles[k].parameters.primary);
  for (double z : ns) std::printf("  Neimark-Sacker at %.8g\n", z);
  ASSERT_EQ(ns.size(), 2u);
  std::sort(ns.begin(), ns.end());
  // AUTO-07p's torus points on the same branch (build/tests/auto07p/undamped_cycles_zeta_y.csv,
  // NTST 200 NCOL 4).
  constexpr double kAutoTorusUpper = 0.009644449346, kAutoTorusLower = 0.008935913914;
  constexpr double kAgainstAuto = 1e-3;  // the brief's bound: two discretisations, one orbit
  EXPECT_NEAR(ns[1], kAutoTorusUpper, kAgainstAuto * kAutoTorusUpper);
  EXPECT_NEAR(ns[0], kAutoTorusLower, kAgainstAuto * kAutoTorusLower);
  // Unstable between the Hopf point and the upper Neimark-Sacker point, stable below the lower.
  int unstable = 0, stable = 0;
  for (std::size_t k = 1; k < b.cycles.size(); ++k) {
    const Cycle& cyc = b.cycles[k];
    if (cyc.event != CycleEvent::kNone) continue;
    const double z = cyc.parameters.primary;
    if (z > ns[1] && z < hopf.parameters.primary) {
      EXPECT_FALSE(cyc.stable()) << "cycle " << k << " at " << z;
      ++unstable;
    } else if (z < ns[0]) {
      EXPECT_TRUE(cyc.stable()) << "cycle " << k << " at " << z;
      ++stable;
    }
  }
  EXPECT_GE(unstable, 3);
  EXPECT_GE(stable, 3);
}

// ---------------------------------------------------------------------------------------------
// The subcritical guidance Hopf point at kappa 5.

TEST(BifurcationDrive, SubcriticalGuidanceHopfFoldsBackIntoStableCycles) {
  const BifurcationRequest r = cycleRequest("guidance_damping_degree", 0.05, 0.0, 150);
  const AnalysisCase c = subcriticalCase();
  const BifurcationDiagram d = bifurcationDiagram(c, r);
  ASSERT_FALSE(d.cycle_branches.empty());
  const auto& hopf = d.equilibria.points[static_cast<std::size_t>(d.cycle_branches.front().hopf_index)];
  const CycleBranch& b = d.cycle_branches.front().branch;
  const Cycle* fold = nullptr;
  for (std::size_t k : b.special)
    if (b.cycles[k].event == CycleEvent::kFold) fold = &b.cycles[k];
  std::printf("kappa 5: Hopf in zeta_y %.8g (l1 %.4g); %zu cycles, end %s; fold %.8g (traction amplitude %.6g N)\n",
              hopf.parameters.primary, hopf.first_lyapunov, b.cycles.size(), continuation::toString(b.end),
              fold ? fold->parameters.primary : -1.0, fold ? fold->output_amplitudes[DriveSystem::kTractionForce] : 0.0);
  EXPECT_GT(hopf.first_lyapunov, 0);
  ASSERT_NE(fold, nullptr);
  EXPECT_GT(fold->parameters.primary, hopf.parameters.primary);
  // Before the fold (from the Hopf point up to it): unstable; after it (back down): stable.
  bool past_fold = false;
  int before = 0, after = 0;
  for (std::size_t k = 1; k < b.cycles.size(); ++k) {
    const Cycle& cyc = b.cycles[k];
    if (&cyc == fold) {
      past_fold = true;
      continue;
    }
    if (cyc.event != CycleEvent::kNone) continue;
    if (!past_fold) {
      EXPECT_GT(cyc.parameters.primary, hopf.parameters.primary) << "cycle " << k;
      if (std::abs(largestMultiplier(cyc) - 1) <= kUnitCircleResolution) {
        // Undecided: only next to the Hopf point, before any decided cycle.
        EXPECT_EQ(before, 0) << "cycle " << k << " at " << cyc.parameters.primary;
        continue;
      }
      EXPECT_FALSE(cyc.stable()) << "cycle " << k << " at " << cyc.parameters.primary;
      EXPECT_GT(largestMultiplier(cyc), 1.0) << "cycle " << k;
      ++before;
    } else if (cyc.parameters.primary > hopf.parameters.primary) {
      EXPECT_TRUE(cyc.stable()) << "cycle " << k << " at " << cyc.parameters.primary;
      ++after;
    }
  }
  EXPECT_GE(before, 5);
  EXPECT_GE(after, 2);
  std::printf("  %d unstable cycles from the Hopf point to the fold, %d stable ones past it above the Hopf point\n", before, after);
}

// The coexistence margin (coexistenceMargin) of the same case: negative between the Hopf point
// (0.011749) and the fold (0.011926) of the guidance degree, positive above the fold. Each call
// continues the guidance cycle branch with the library's own options (about 10 s here).
TEST(BifurcationDrive, CoexistenceMarginChangesSignAtTheFold) {
  const AnalysisCase c = subcriticalCase();
  for (const double degree : {0.0118, 0.02}) {
    AnalysisCase at = c;
    at.set("guidance_damping_degree", degree);
    const CoexistenceMargin m = coexistenceMargin(at);
    std::printf("  coexistence margin at zeta_y %.4g: %.6g (guidance: Hopf %.8g, fold %.8g, margin %.6g)\n", degree,
                m.margin, m.guidance.hopf_degree, m.guidance.fold_degree, m.guidance.margin);
    EXPECT_GT(m.guidance.first_lyapunov, 0);
    EXPECT_GT(m.guidance.fold_degree, m.guidance.hopf_degree);
    EXPECT_LT(m.guidance.hopf_degree, 0.0118);
    EXPECT_GT(m.guidance.fold_degree, 0.0118);
    EXPECT_LT(m.guidance.fold_degree, 0.02);
    if (degree < m.guidance.fold_degree) {
      EXPECT_LT(m.guidance.margin, 0) << degree;
      EXPECT_LT(m.margin, 0) << degree;
    } else {
      EXPECT_GT(m.guidance.margin, 0) << degree;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Two routes to the same equilibrium.

TEST(BifurcationDrive, ContinuedRegimeEqualsResolvedOperatingPoint) {
  BifurcationRequest r;
  r.parameter = "static_friction";
  r.from = 0.29585;
  r.to = 0.35;
  r.max_cycle_branches = 0;
  r.equilibria.max_points = 12;
  const AnalysisCase c = referenceCase();
  const BifurcationDiagram d = bifurcationDiagram(c, r);
  ASSERT_GE(d.equilibria.points.size(), 4u);
  // Both solve the regime's equations to round-off (Newton to 1e-12); 1e-8 of the state's scale
  // leaves room for the conditioning of the descending branch.
  constexpr double kSameRegime = 1e-8;
  const std::size_t n = d.equilibria.points.size();
  for (std::size_t k : {std::size_t{0}, n / 3, 2 * n / 3, n - 1}) {
    const EquilibriumPoint& e = d.equilibria.points[k];
    AnalysisCase at = c;
    at.static_friction = e.parameters.primary;
    const OperatingPointResult op = operatingPoint(at);
    const Vector x = continuation::toVector(op.regime.state);
    double worst = 0;
    for (int i = 0; i < x.size(); ++i)
      worst = std::max(worst, std::abs(e.state[i] - x[i]) / std::max(std::abs(x[i]), 1e-300 + std::abs(e.state[i])));
    const Vector diff = e.state - x;
    const double relative = diff.norm() / x.norm();
    std::printf("static friction %.6g: |continued - resolved| / |resolved| = %.3g (worst component %.3g)\n",
                e.parameters.primary, relative, worst);
    for (int i = 0; i < x.size(); ++i)
      EXPECT_NEAR(e.state[i], x[i], kSameRegime * std::max(std::abs(x[i]), x.norm() * 1e-3))
          << "state " << i << " at mu_s " << e.parameters.primary;
  }
}

// ---------------------------------------------------------------------------------------------
// Cancellation.

TEST(BifurcationDrive, CancelledTokenStopsCycleContinuation) {
  const ReferenceBranch& b = referenceBranch();
  ASSERT_NE(b.hopf, nullptr);
  const DriveSystem sys(caseDriveFamily(referenceCase(), "coupling_damping_degree"), "coupling_damping_degree");
  continuation::ContinuationOptions o;
  o.parameter_min = 0;
  o.parameter_max = 0.1;
  o.direction = -1;
  o.max_points = 2000;
  // Cancelled once the continuation has run for a while (its 50th check), not before it starts.
  CancellationToken token;
  int checks = 0;
  token.setProbe([&checks] { return ++checks > 50; }, "test: cancelled mid-branch");
  const auto start = std::chrono::steady_clock::now();
  {
    CancellationScope scope(&token);
    EXPECT_THROW((void)continuation::continueCyclesFromHopf(sys, *b.hopf, o), CancelledError);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("cancelled after %d checks, %.3f s\n", checks, seconds);
  constexpr double kStopsPromptly_s = 5.0;  // 2000 points would take far longer
  EXPECT_LT(seconds, kStopsPromptly_s);
  // An already cancelled token stops it at once.
  CancellationToken cancelled;
  cancelled.cancel("test: cancelled before");
  CancellationScope scope(&cancelled);
  EXPECT_THROW((void)continuation::continueCyclesFromHopf(sys, *b.hopf, o), CancelledError);
}

// ---------------------------------------------------------------------------------------------
// The fold-of-cycles curve in (zeta_y, kappa) through the fold at kappa 5.

// The fold of the guidance cycles at kappa 5 on a system over (zeta_y, kappa): the equilibria
// from zeta_y 0.05 down to the Hopf point, its cycles up to their fold.
struct SubcriticalFold {
  DriveSystem sys{caseDriveFamily(subcriticalCase(), "guidance_damping_degree", "creepage_ratio"),
                  "guidance_damping_degree", "creepage_ratio"};
  Cycle fold;
  SubcriticalFold() {
    const Parameters p0{0.05, 5.0};
    AnalysisCase at = subcriticalCase();
    at.set("guidance_damping_degree", p0.primary);
    const OperatingPointResult op = operatingPoint(at);
    continuation::ContinuationOptions eq;
    eq.parameter_min = 0.0;
    eq.parameter_max = 0.05;
    eq.direction = -1;
    const continuation::EquilibriumBranch e = continuation::continueEquilibria(sys, continuation::toVector(op.regime.state), p0, eq);
    for (std::size_t k : e.special) {
      if (e.points[k].event != EquilibriumEvent::kHopf) continue;
      continuation::ContinuationOptions o = eq;
      o.max_points = 60;
      o.max_step = 0.5;
      const CycleBranch b = continuation::continueCyclesFromHopf(sys, e.points[k], o);
      for (std::size_t i : b.special)
        if (b.cycles[i].event == CycleEvent::kFold) fold = b.cycles[i];
      break;
    }
  }
};

// The unit null vector (weighted norm) of a Jacobian J of the weighted unknowns, oriented like `like`.
Vector nullVector(const Matrix& j, const Vector& weights, const Vector& like) {
  Eigen::JacobiSVD<Matrix> svd(j * weights.cwiseInverse().asDiagonal(), Eigen::ComputeFullV);
  Vector t = svd.matrixV().col(j.cols() - 1).cwiseQuotient(weights);
  return t.cwiseProduct(weights).dot(like.cwiseProduct(weights)) < 0 ? Vector(-t) : t;
}

// The weighted cosine of two directions.
double weightedCosine(const Vector& a, const Vector& b, const Vector& w) {
  return a.cwiseProduct(w).dot(b.cwiseProduct(w)) / (a.cwiseProduct(w).norm() * b.cwiseProduct(w).norm());
}

// The fold system's Jacobian (the shooting rows exact from the variational equations, their
// parameter columns and the fold condition's row from differences of exact Jacobians) against
// central differences of its residual, column by column: at the fold, at a predictor off the
// curve (the references of the fold), and there again after its references moved to it (the
// phase condition's reference and the bordering vectors) — a missing derivative (of the
// bordering vectors, of a moving phase condition, in the second parameter) is an O(1) error of
// a column and of the curve's tangent. The tangent carried across the move agrees with the
// moved system's null vector: with Poincaré's phase condition on x_0 the two differed by O(1)
// (cosine 0.56 at kappa 4.655) and the curve stopped there.
TEST(BifurcationDrive, FoldSystemJacobianMatchesDifferences) {
  static const SubcriticalFold start;
  ASSERT_EQ(start.fold.event, CycleEvent::kFold);
  continuation::CycleFoldSystem f(start.sys, start.fold);
  const Vector w = f.weights();
  const Vector u0 = f.start();
  Matrix j0;
  const Vector r0 = f.residual(u0, &j0);
  EXPECT_LT(r0.norm(), 1e-9) << "the located fold solves the system";
  Vector guess = Vector::Zero(f.size());
  guess[f.secondaryIndex()] = -1;
  const Vector t0 = nullVector(j0, w, guess);
  // A step as the curve takes them (max_step 0.5 scaled units).
  constexpr double kStep = 0.5;
  const Vector u1 = u0 + kStep * t0;
  // Central differences of scaled step 1e-4 (1e-4 of a 1 % slip): truncation ~1e-8 of a column
  // (measured 1.2e-8). The fold row's own differences: central along v (scaled step 1e-5), one-
  // sided in the parameters (steps ~1e-6: truncation ~1e-6 of the row, measured 1.1e-6). A
  // missing or wrong derivative is an O(1) relative error of its column.
  constexpr double kScaledStep = 1e-4;
  constexpr double kShootingColumns = 1e-6;  // relative, per column of the shooting rows
  constexpr double kFoldRow = 1e-4;          // relative, the fold condition's row (weighted norm)
  auto check = [&](const Vector& u, const std::string& where) {
    Matrix j;
    (void)f.residual(u, &j);
    const int last = static_cast<int>(j.rows()) - 1;
    const Matrix d = test::foldSystemDifferences(f, u, kScaledStep);
    double worst = 0;
    for (int k = 0; k < f.size(); ++k) {
      const double e = (j.col(k).head(last) - d.col(k).head(last)).norm() / d.col(k).head(last).norm();
      worst = std::max(worst, e);
      EXPECT_LT(e, kShootingColumns) << where << ": shooting rows, column " << k;
    }
    const Vector gj = j.row(last).transpose().cwiseQuotient(w), gd = d.row(last).transpose().cwiseQuotient(w);
    const double eg = (gj - gd).norm() / gd.norm();
    EXPECT_LT(eg, kFoldRow) << where << ": the fold condition's row";
    for (int k : {f.periodIndex(), f.primaryIndex(), f.secondaryIndex()})
      EXPECT_NEAR(j(last, k), d(last, k), kFoldRow * gd.norm() * w[k]) << where << ": the fold condition in unknown " << k;
    std::printf("  %s: shooting columns within %.2e, the fold row within %.2e (relative)\n", where.c_str(), worst, eg);
    return j;
  };
  (void)check(u0, "at the fold (kappa 5)");
  (void)check(u1, "at a predictor 0.5 along the tangent");
  f.accept(u1);
  const Matrix j1 = check(u1, "there with the references moved to it");
  const Vector carried = f.phaseTangent(u1, t0);
  const double cosine = weightedCosine(carried, nullVector(j1, w, t0), w);
  std::printf("  tangent carried across the move: cosine %.8f with the moved system's null vector\n", cosine);
  // Off the curve by the step's curvature: the tangents differ by O(step x curvature) there.
  constexpr double kSameTangent = 0.999;
  EXPECT_GT(cosine, kSameTangent);
}

// The curve from the fold at kappa 5 down to kappa 4.2 (the range the one-parameter branches
// fold over: zeta_y 0.013568 at 4.2, 0.012708 at 4.6; amplitudes 116 .. 445 kN, far from the
// Bautin point at 4.04) reaches the bound and passes through the one-parameter fold at 4.6.
// Was disabled: with Poincaré's phase condition on x_0 it stopped at kappa 4.655 (tangent wrong
// by O(1) after each move of the phase plane, see FoldSystemJacobianMatchesDifferences).
TEST(BifurcationDrive, FoldCurveFollowsTheOneParameterFolds) {
  auto foldAt = [](double kappa) {
    const BifurcationRequest r = cycleRequest("guidance_damping_degree", 0.05, 0.0, 80);
    AnalysisCase c = subcriticalCase();
    c.creepage_ratio = kappa;
    const BifurcationDiagram d = bifurcationDiagram(c, r);
    for (const auto& b : d.cycle_branches)
      for (std::size_t k : b.branch.special)
        if (b.branch.cycles[k].event == CycleEvent::kFold) return b.branch.cycles[k].parameters.primary;
    return -1.0;
  };
  BifurcationRequest r = cycleRequest("guidance_damping_degree", 0.05, 0.0, 150);
  r.second = "creepage_ratio";
  r.second_from = 5.0;
  r.second_to = 4.2;
  const BifurcationDiagram d = bifurcationDiagram(subcriticalCase(), r);
  ASSERT_EQ(d.fold_curves.size(), 1u);
  const auto& curve = d.fold_curves.front();
  EXPECT_EQ(curve.end, BranchEnd::kParameterBound);
  double lowest = 5.0;
  for (const auto& p : curve.points) lowest = std::min(lowest, p.parameters.secondary);
  std::printf("fold curve: %zu points, kappa %.6g .. %.6g (zeta_y %.8g .. %.8g), end %s\n", curve.points.size(),
              curve.points.front().parameters.secondary, curve.points.back().parameters.secondary,
              curve.points.front().parameters.primary, curve.points.back().parameters.primary,
              continuation::toString(curve.end));
  constexpr double kReachesBound = 1e-3;  // the last point lands within 1e-4 of the range inside
  EXPECT_LT(lowest, 4.2 + kReachesBound);
  // Near kappa 4.6 the curve passes through the fold of the one-parameter branch: at the curve's
  // point nearest 4.6, the branch in zeta_y at that kappa folds at the curve's zeta_y.
  const continuation::CurvePoint* near = &curve.points.front();
  for (const auto& p : curve.points)
    if (std::abs(p.parameters.secondary - 4.6) < std::abs(near->parameters.secondary - 4.6)) near = &p;
  EXPECT_NEAR(near->parameters.secondary, 4.6, 0.1);
  const double expected = foldAt(near->parameters.secondary);
  ASSERT_GT(expected, 0);
  // The same discrete fold up to the two discretisations (each branch chooses its RK4 steps at
  // its start: ~1e-9) and the fold's location on the branch (locate_tolerance 1e-10); 1e-6 of
  // zeta_y is a thousandth of the curve's change over one of its steps.
  constexpr double kSameFold = 1e-6;
  EXPECT_NEAR(near->parameters.primary, expected, kSameFold * expected);
  std::printf("  at kappa %.6g: the curve %.10g, the one-parameter fold %.10g (%.2e)\n", near->parameters.secondary,
              near->parameters.primary, expected, near->parameters.primary / expected - 1);
}

}  // namespace
}  // namespace wheelset
