// Speed of the wheelset models (issue: exact frequency solve, 2000-point receptance).
// Run: build/tests/bench_wheelset (figures go to the README's Performance section).

#include <benchmark/benchmark.h>

#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/wheelset/torsion_model.hpp"

namespace {

using namespace wheelset;

void BM_TorsionExactFrequencies(benchmark::State& state) {
  const TorsionModel model(WheelsetParameters::reference());
  for (auto _ : state) benchmark::DoNotOptimize(model.modes(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_TorsionExactFrequencies)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_BendingExactFrequencies(benchmark::State& state) {
  const BendingModel model(WheelsetParameters::reference(), true);
  for (auto _ : state) benchmark::DoNotOptimize(model.modes(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_BendingExactFrequencies)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_TorsionModelConstructionAndModes(benchmark::State& state) {
  const WheelsetParameters p = WheelsetParameters::reference();
  for (auto _ : state) benchmark::DoNotOptimize(TorsionModel(p).modes(2));
}
BENCHMARK(BM_TorsionModelConstructionAndModes)->Unit(benchmark::kMicrosecond);

void BM_TorsionReceptance2000(benchmark::State& state) {
  const TorsionModel model(WheelsetParameters::reference());
  const auto grid = FrequencyGrid::linear(1.0, 1000.0, 2000);
  const bool exact = state.range(0) == 1;
  for (auto _ : state)
    benchmark::DoNotOptimize(exact ? model.exactReceptance(grid, 0.02, model.standardProbes())
                                   : model.modalReceptance(grid, 2, model.standardProbes()));
  state.SetLabel(exact ? "exact" : "modal, rigid + 2 elastic (modes solved inside)");
}
BENCHMARK(BM_TorsionReceptance2000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_BendingReceptance2000(benchmark::State& state) {
  const BendingModel model(WheelsetParameters::reference(), true);
  const auto grid = FrequencyGrid::linear(1.0, 1000.0, 2000);
  const bool exact = state.range(0) == 1;
  for (auto _ : state)
    benchmark::DoNotOptimize(exact ? model.exactReceptance(grid, 0.02, model.symmetricLoad(), model.wheelProbes())
                                   : model.modalReceptance(grid, 2, model.symmetricLoad(), model.wheelProbes()));
  state.SetLabel(exact ? "exact" : "modal, 2 rigid + 2 elastic (modes solved inside)");
}
BENCHMARK(BM_BendingReceptance2000)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
