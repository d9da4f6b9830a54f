// Speed of the continuation library on the drive (case/bifurcation.hpp, continuation/*.hpp):
//   BM_CycleBranch  the branch of torsion cycles born at the coupling Hopf point of the reference
//                   descending regime (kappa 2, dry mu_s 0.29585, zeta_H = 0.01214), continued
//                   down to zeta_a = 0 in at least 100 cycles (target: 1 s on one core);
//   BM_FoldCurve    the curve of folds of cycles in (guidance_damping_degree, creepage_ratio)
//                   through the fold at kappa 5 (zeta_y = 0.011926), over kappa 4.2 .. 6 (target:
//                   10 s on 2 cores; the library runs the Jacobians of the gradient of its test
//                   function on a second thread itself).
// The Hopf point and the fold are located once, outside the timing; each iteration builds its own
// drive system (whose model cache would otherwise be warm). Run: build/tests/bench_bifurcation.

#include <benchmark/benchmark.h>

#include <stdexcept>

#include "wheelset/case/bifurcation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/continuation/cycle_continuation.hpp"
#include "wheelset/continuation/two_parameter.hpp"
#include "wheelset/drive/stationary_regime.hpp"

namespace {

using namespace wheelset;
using namespace wheelset::continuation;

AnalysisCase referenceCase(double kappa) {
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = kappa;
  c.static_friction = staticFrictionForNominalAdhesionLimit(RailCondition::kDry);
  return c;
}

const EquilibriumPoint& firstHopf(const EquilibriumBranch& b) {
  for (std::size_t k : b.special)
    if (b.points[k].event == EquilibriumEvent::kHopf) return b.points[k];
  throw std::runtime_error("no Hopf point on the branch");
}

// The coupling Hopf point at the reference (kappa 2).
const EquilibriumPoint& couplingHopf() {
  static const EquilibriumPoint h = [] {
    BifurcationRequest r;
    r.parameter = "coupling_damping_degree";
    r.from = 0.1;
    r.to = 0.0;
    r.max_cycle_branches = 0;
    return firstHopf(bifurcationDiagram(referenceCase(2.0), r).equilibria);
  }();
  return h;
}

ContinuationOptions cycleOptions(double lo, double hi, int direction, int max_points, double max_step) {
  ContinuationOptions o;
  o.parameter_min = lo;
  o.parameter_max = hi;
  o.direction = direction;
  o.max_points = max_points;
  o.max_step = max_step;
  return o;
}

void BM_CycleBranch(benchmark::State& state) {
  const AnalysisCase c = referenceCase(2.0);
  const EquilibriumPoint& hopf = couplingHopf();
  // Steps small enough for >= 100 cycles between the Hopf point and zeta_a = 0.
  const ContinuationOptions o = cycleOptions(0.0, 0.1, -1, 200, 0.027);
  std::size_t cycles = 0;
  for (auto _ : state) {
    const DriveSystem sys(caseDriveFamily(c, "coupling_damping_degree"), "coupling_damping_degree");
    const CycleBranch b = continueCyclesFromHopf(sys, hopf, o);
    cycles = b.cycles.size();
    benchmark::DoNotOptimize(b);
  }
  state.counters["cycles"] = static_cast<double>(cycles);
  state.SetLabel("reference kappa 2, zeta_a from the Hopf point 0.01214 to 0, auto RK4 steps, 4 segments");
}
BENCHMARK(BM_CycleBranch)->Unit(benchmark::kMillisecond);

// The fold of cycles at kappa 5 on a system over (guidance_damping_degree, creepage_ratio).
struct FoldStart {
  AnalysisCase c = referenceCase(5.0);
  Cycle fold;
  FoldStart() {
    const DriveSystem sys(caseDriveFamily(c, "guidance_damping_degree", "creepage_ratio"), "guidance_damping_degree",
                          "creepage_ratio");
    const Parameters p0{0.05, 5.0};
    AnalysisCase at = c;
    at.set("guidance_damping_degree", p0.primary);
    const ParameterTable t = parameterTable(at);
    const OperatingPointResult op = resolveOperatingPoint(at, caseDriveBase(at, t, caseWheelset(at, t)));
    ContinuationOptions eq;
    eq.parameter_min = 0.0;
    eq.parameter_max = 0.05;
    eq.direction = -1;
    const EquilibriumBranch equilibria = continueEquilibria(sys, toVector(op.regime.state), p0, eq);
    const EquilibriumPoint& hopf = firstHopf(equilibria);
    const CycleBranch b = continueCyclesFromHopf(sys, hopf, cycleOptions(0.0, 0.05, -1, 60, 0.5));
    for (std::size_t k : b.special)
      if (b.cycles[k].event == CycleEvent::kFold) {
        fold = b.cycles[k];
        return;
      }
    throw std::runtime_error("no fold of cycles at kappa 5");
  }
};

void BM_FoldCurve(benchmark::State& state) {
  static const FoldStart start;
  TwoParameterOptions o;
  o.secondary_min = 4.2;
  o.secondary_max = 6.0;
  o.curve.parameter_min = 0.0;
  o.curve.parameter_max = 0.2;
  // Steps of up to 0.5 scaled units (the default 0.05 takes ~750 points and ~100 s to cover it),
  // the first 0.05 (from the default 1e-3 the growth by 1.5 takes 15 points each way to reach 0.5).
  o.curve.max_step = 0.5;
  o.curve.initial_step = 0.05;
  std::size_t points = 0;
  double lo = 0, hi = 0;
  for (auto _ : state) {
    const DriveSystem sys(caseDriveFamily(start.c, "guidance_damping_degree", "creepage_ratio"),
                          "guidance_damping_degree", "creepage_ratio");
    const TwoParameterCurve curve = continueCycleFoldCurve(sys, start.fold, o);
    points = curve.points.size();
    lo = curve.points.front().parameters.secondary;
    hi = curve.points.back().parameters.secondary;
    benchmark::DoNotOptimize(curve);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["kappa_first"] = lo;
  state.counters["kappa_last"] = hi;
  state.SetLabel("fold of cycles from zeta_y 0.011926 at kappa 5, kappa 4.2 .. 6, the library's 2 threads");
}
// CPU: the process's (both threads), against the wall-clock Time: on a loaded machine the wall
// time measures the other programs too.
BENCHMARK(BM_FoldCurve)->Unit(benchmark::kMillisecond)->Iterations(1)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
