// Speed of the vertical interaction model: the coupled FRF on 4000 frequency lines, the
// response spectra of the reference excitation, and the 30 s contact-force synthesis at 10 kHz.
// Run: build/tests/bench_vertical (figures go to the README's Performance section).

#include <benchmark/benchmark.h>

#include <numbers>

#include "wheelset/vertical/vertical_interaction.hpp"

namespace {

using namespace wheelset;

void BM_VerticalFrf4000(benchmark::State& state) {
  const auto m = VerticalInteraction::reference(PadPreset::kRigid);
  const auto grid = FrequencyGrid::linear(0.25, 1000.0, 4000);
  for (auto _ : state) benchmark::DoNotOptimize(m.frf(grid));
  state.SetLabel("all 5 outputs, 2x2 per line");
}
BENCHMARK(BM_VerticalFrf4000)->Unit(benchmark::kMillisecond);

void BM_VerticalModelConstruction(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(VerticalInteraction::reference(PadPreset::kRigid));
  state.SetLabel("wheelset modes, vehicle matrices, Hertz contact");
}
BENCHMARK(BM_VerticalModelConstruction)->Unit(benchmark::kMicrosecond);

void BM_ContactForces30sAt10kHz(benchmark::State& state) {
  const auto m = VerticalInteraction::reference(PadPreset::kRigid);
  const auto lines = roughnessLines(RoughnessExcitation::reference(), 71.4 / 3.6, LineGrid{0.2, 1000.0});
  const auto phases = drawPhases(lines.frequency_hz.size(), PhaseOptions{1, false});
  const TimeGrid grid{10000.0, 30.0};
  for (auto _ : state) {
    const auto s = responseSpectra(m, lines, phases);
    benchmark::DoNotOptimize(contactForceSeries(s, m.staticWheelLoad(), grid));
  }
  state.SetLabel("5000 lines: spectra + synthesis of Q1, Q2 (300000 samples each)");
}
BENCHMARK(BM_ContactForces30sAt10kHz)->Unit(benchmark::kMillisecond);

}  // namespace
