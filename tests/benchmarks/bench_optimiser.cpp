// Parallel evaluation and the reference design optimisation (issue 8 acceptance): a batch of 64
// case evaluations and one finite-difference gradient (7 cases: centre + 2 x 3 variables) on 1
// and 2 threads, and the whole reference study (3 variables, time-domain re-check included).
// The speed-up is the ratio of the 1- and 2-thread rows of the same run.
#include <benchmark/benchmark.h>

#include "wheelset/optimiser/batch_evaluation.hpp"
#include "wheelset/optimiser/design_optimisation.hpp"

namespace {

using namespace wheelset;
using namespace wheelset::optimiser;

// Design points around the reference: guidance stiffness and coupling damping vary (loads
// reused), or the crown position too (new vertical model per case).
std::vector<AnalysisCase> designCases(int count, bool move_crown) {
  std::vector<AnalysisCase> cases;
  for (int k = 0; k < count; ++k) {
    AnalysisCase c;
    c.pads = PadPreset::kElastic;
    c.guidance_stiffness_n_m = 5e6 + 55e6 * k / count;
    c.coupling_damping_degree = 0.01 + 0.49 * ((k * 7) % count) / count;
    if (move_crown) c.crown_position_m = 0.7 + 0.5 * ((k * 11) % count) / count;
    cases.push_back(c);
  }
  return cases;
}

void BM_Batch64(benchmark::State& state) {
  const auto cases = designCases(64, state.range(1) != 0);
  for (auto _ : state)
    benchmark::DoNotOptimize(evaluateBatch(cases, {CaseOutput::kTractionForceRms}, static_cast<int>(state.range(0))));
  state.SetItemsProcessed(state.iterations() * 64);
}
BENCHMARK(BM_Batch64)->ArgNames({"threads", "crown"})->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Gradient(benchmark::State& state) {
  const auto cases = designCases(7, true);
  for (auto _ : state)
    benchmark::DoNotOptimize(evaluateBatch(cases, {CaseOutput::kTractionForceRms}, static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Gradient)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReferenceOptimisation(benchmark::State& state) {
  for (auto _ : state) {
    DesignOptions o;
    o.threads = static_cast<int>(state.range(0));
    benchmark::DoNotOptimize(optimiseDesign(DesignProblem::reference(), o));
  }
}
BENCHMARK(BM_ReferenceOptimisation)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(1);

}  // namespace
