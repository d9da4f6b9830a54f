// Speed of the rail receptance (MODEL.md §3) on the lines of the NumPy peer
// ../shared/bench/numpy_track.py: 1500 lines 20-3000 Hz, viscous pad and ballast with that
// script's parameters (UIC60 rail). scripts/bench_track_vs_numpy.sh runs both and prints the
// ratio. Run: build/tests/bench_track.

#include <benchmark/benchmark.h>

#include <numbers>

#include "wheelset/vertical/track.hpp"

namespace {

using namespace wheelset;

// The peer's track: EI = 210e9 * 3038.3e-8 N m^2, 60.2 kg/m, pad 300 MN/m^2 and 3e4 N s/m^2,
// sleeper 250 kg/m, ballast 100 MN/m^2 and 8e4 N s/m^2, all per metre of rail.
TrackParameters peerTrack() {
  TrackParameters p;
  p.rail_bending_stiffness_nm2 = 210e9 * 3038.30e-8;
  p.rail_mass_per_length_kg_m = 60.2;
  p.pad_stiffness_n_m2 = 300e6;
  p.pad_damping_ns_m2 = 3e4;
  p.sleeper_mass_per_length_kg_m = 250.0;
  p.ballast_stiffness_n_m2 = 100e6;
  p.ballast_damping_ns_m2 = 8e4;
  p.damping = TrackDamping::kViscous;
  return p;
}

constexpr int kPeerLines = 1500;

void BM_RailReceptance1500(benchmark::State& state) {
  const TrackParameters p = peerTrack();
  const auto grid = FrequencyGrid::linear(20.0, 3000.0, kPeerLines);
  for (auto _ : state) benchmark::DoNotOptimize(railReceptance(p, grid));
  state.SetLabel("1500 lines 20-3000 Hz, viscous (the NumPy peer's case), one grid call");
}
BENCHMARK(BM_RailReceptance1500)->Unit(benchmark::kMicrosecond);

void BM_RailReceptance1500Scalar(benchmark::State& state) {
  const TrackParameters p = peerTrack();
  const auto grid = FrequencyGrid::linear(20.0, 3000.0, kPeerLines);
  for (auto _ : state)
    for (double f : grid.hz()) benchmark::DoNotOptimize(railReceptance(p, 2.0 * std::numbers::pi * f));
  state.SetLabel("the same, 1500 scalar calls (each validating)");
}
BENCHMARK(BM_RailReceptance1500Scalar)->Unit(benchmark::kMicrosecond);

void BM_TrackParametersValidate(benchmark::State& state) {
  const TrackParameters p = peerTrack();
  for (auto _ : state) {
    p.validate();
    benchmark::ClobberMemory();
  }
  state.SetLabel("a passing validation");
}
BENCHMARK(BM_TrackParametersValidate)->Unit(benchmark::kNanosecond);

}  // namespace
