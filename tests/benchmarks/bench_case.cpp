// Speed of one objective evaluation at a new design point, as the optimiser's inner loop sees
// it: the reference AnalysisCase (adhesion limit, rigid pads, 4000 load lines) evaluated by a
// CaseEvaluator for the linearised traction-force RMS, the crown position changed on every
// iteration (so the wheelset modes, the vertical model, the loads, the operating point and the
// drive linearisation are all recomputed). Run: build/tests/bench_case.

#include <benchmark/benchmark.h>

#include "wheelset/case/case_evaluation.hpp"

namespace {

using namespace wheelset;

void BM_CaseNewCrownPosition(benchmark::State& state) {
  CaseEvaluator evaluator;
  AnalysisCase c;
  const std::vector<CaseOutput> outputs = {CaseOutput::kTractionForceRms};
  // Crown positions cycling over 0.70-0.72 m (the reference is 0.708 m): a new point each time.
  constexpr int kPositions = 64;
  int k = 0;
  for (auto _ : state) {
    c.crown_position_m = 0.70 + 0.02 * static_cast<double>(k++ % kPositions) / kPositions;
    benchmark::DoNotOptimize(evaluator.evaluate(c, outputs));
  }
  state.SetLabel("traction_force_rms_n, crown_position_m changed each iteration");
}
BENCHMARK(BM_CaseNewCrownPosition)->Unit(benchmark::kMillisecond);

void BM_CaseNewGuidanceDamping(benchmark::State& state) {
  CaseEvaluator evaluator;
  AnalysisCase c;
  const std::vector<CaseOutput> outputs = {CaseOutput::kTractionForceRms};
  constexpr int kValues = 64;
  int k = 0;
  for (auto _ : state) {
    c.guidance_damping_degree = 0.05 + 0.1 * static_cast<double>(k++ % kValues) / kValues;
    benchmark::DoNotOptimize(evaluator.evaluate(c, outputs));
  }
  state.SetLabel("traction_force_rms_n, guidance_damping_degree changed each iteration (loads reused)");
}
BENCHMARK(BM_CaseNewGuidanceDamping)->Unit(benchmark::kMillisecond);

}  // namespace
