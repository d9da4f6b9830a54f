// 30 s of contact-force-like synthesis at 10 kHz, two rails, for the reference excitation
// (CNOSSOS-EU M + ERRI B176 low level) at 71.4 km/h up to 1 kHz, df = 0.2 Hz (5000 lines).
#include <benchmark/benchmark.h>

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

}  // namespace
