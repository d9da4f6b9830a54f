// 30 s of contact-force-like synthesis at 10 kHz, two rails, for the reference excitation
// (CNOSSOS-EU M + ERRI B176 low level) at 71.4 km/h up to 1 kHz, df = 0.2 Hz (5000 lines);
// and the FFTs of the drive's time domain at a smooth and a non-smooth record length: the
// one-period load synthesis (4000 lines, df = 0.25 Hz) and the amplitude spectrum of a 28 s record.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "wheelset/numerics/signal_analysis.hpp"
#include "wheelset/vertical/roughness.hpp"
#include "wheelset/numerics/time_synthesis.hpp"

namespace {

using namespace wheelset;

void run(benchmark::State& state, SynthesisMethod method) {
  const RoughnessLines l = roughnessLines(RoughnessExcitation::reference(), 71.4 / 3.6, {0.2, 1000.0});
  const std::vector<Complex> z(l.amplitude_m.begin(), l.amplitude_m.end());
  const TimeGrid tg{10000.0, 30.0};
  for (auto _ : state) {
    const RailPhases p = drawPhases(l.frequency_hz.size(), {1, false});
    auto x1 = synthesise(l.frequency_hz, z, p.rail1_rad, 0.0, tg, method);
    auto x2 = synthesise(l.frequency_hz, z, p.rail2_rad, 0.0, tg, method);
    benchmark::DoNotOptimize(x1.data());
    benchmark::DoNotOptimize(x2.data());
  }
  state.counters["lines"] = static_cast<double>(l.frequency_hz.size());
  state.counters["samples"] = static_cast<double>(tg.samples());
}

void BM_Synthesis30sTwoRailsFft(benchmark::State& s) { run(s, SynthesisMethod::kFft); }
void BM_Synthesis30sTwoRailsPhasor(benchmark::State& s) { run(s, SynthesisMethod::kPhasorRecursion); }
BENCHMARK(BM_Synthesis30sTwoRailsFft)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Synthesis30sTwoRailsPhasor)->Unit(benchmark::kMillisecond)->Iterations(1);

// One 4 s load period on the RK4 stage grid (2/h samples per second), default method: 32 000
// samples at h = 2.5e-4 s; 32 002 = 2 x 16001 (a prime) at h = 2.4999e-4 s rounded to 16 001
// steps per period.
void BM_SynthesisOneLoadPeriod(benchmark::State& state) {
  const RoughnessLines l = roughnessLines(RoughnessExcitation::reference(), 71.4 / 3.6, {0.25, 1000.0});
  const std::vector<Complex> z(l.amplitude_m.begin(), l.amplitude_m.end());
  const RailPhases p = drawPhases(l.frequency_hz.size(), {1, false});
  const double period_s = 4.0;
  const TimeGrid tg{static_cast<double>(state.range(0)) / period_s, period_s};
  for (auto _ : state) benchmark::DoNotOptimize(synthesise(l.frequency_hz, z, p.rail1_rad, 0.0, tg).data());
  state.counters["lines"] = static_cast<double>(l.frequency_hz.size());
  state.counters["samples"] = static_cast<double>(tg.samples());
}
BENCHMARK(BM_SynthesisOneLoadPeriod)->Arg(32000)->Arg(32002)->Unit(benchmark::kMillisecond);

// The spectrum of one drive output over the 28 s record: 112 000 = 2^7 5^3 7 samples at
// h = 2.5e-4 s, 112 007 = 7 x 16001 at h = 2.4999e-4 s (a record of 7 load periods).
void BM_AmplitudeSpectrum(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const double fs_hz = static_cast<double>(n) / 28.0;
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t_s = static_cast<double>(k) / fs_hz;
    x[k] = 1e3 + 50.0 * std::cos(2.0 * std::numbers::pi * 22.5 * t_s) + 5.0 * std::sin(2.0 * std::numbers::pi * 313.0 * t_s);
  }
  for (auto _ : state) benchmark::DoNotOptimize(amplitudeSpectrum(x, fs_hz).amplitude.data());
  state.counters["samples"] = static_cast<double>(n);
}
BENCHMARK(BM_AmplitudeSpectrum)->Arg(112000)->Arg(112007)->Unit(benchmark::kMillisecond);

}  // namespace
