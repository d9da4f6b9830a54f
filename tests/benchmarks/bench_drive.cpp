// Speed of the longitudinal drive analyses: the "30 s" forced-response simulation (time domain:
// 4 s transient + a 26 s record, which the solver rounds up to 28 s, whole 4 s periods of the
// 0.25 Hz load lines; 32 s simulated: 128 000 RK4 steps at the default 2.5e-4 s, 640 000 at the
// former 5e-5 s), the linearised frequency-domain RMS (the optimiser's inner loop), and the
// pieces it is made of; and the converter-fed drive (MODEL.md §5b): the Campbell diagram over 200
// speeds and a 60 s start-up. Run: build/tests/bench_drive.

#include <benchmark/benchmark.h>

#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/drive/start_up.hpp"

#include "../support/converter_case.hpp"

namespace {

using namespace wheelset;

const AdhesionLimitCase& referenceCase() {
  static const AdhesionLimitCase c = adhesionLimitCase();  // rigid pads, df = 0.25 Hz, 4000 lines
  return c;
}

void BM_ForcedResponseTimeDomain30s(benchmark::State& state) {
  const auto& c = referenceCase();
  ForcedResponseOptions o;
  o.transient_s = 4.0;
  o.record_s = 26.0;
  if (state.range(0) == 1) o.time_step_s = 5e-5;
  for (auto _ : state) benchmark::DoNotOptimize(forcedResponse(c.model, c.regime, c.loads, o));
  state.SetLabel(state.range(0) == 1 ? "RK4 dt = 5e-5 s (former default), 640000 steps, spectra of 4 outputs"
                                     : "RK4 dt = 2.5e-4 s (default), 128000 steps (4 s + 28 s), spectra of 4 outputs");
}
BENCHMARK(BM_ForcedResponseTimeDomain30s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_LinearisedRms(benchmark::State& state) {
  const auto& c = referenceCase();
  for (auto _ : state) benchmark::DoNotOptimize(linearForcedResponse(c.model, c.regime, c.loads));
  state.SetLabel("linearise + eigen-decomposition + 4000 lines x 5 outputs");
}
BENCHMARK(BM_LinearisedRms)->Unit(benchmark::kMicrosecond);

void BM_LinearisedRmsPrecomputedResponse(benchmark::State& state) {
  const auto& c = referenceCase();
  const DriveFrequencyResponse h(linearise(c.model, c.regime));
  for (auto _ : state) benchmark::DoNotOptimize(linearForcedResponse(h, c.loads));
  state.SetLabel("4000 lines x 5 outputs, lines kept");
}
BENCHMARK(BM_LinearisedRmsPrecomputedResponse)->Unit(benchmark::kMicrosecond);

void BM_LinearisedRmsOnly(benchmark::State& state) {
  const auto& c = referenceCase();
  const DriveFrequencyResponse h(linearise(c.model, c.regime));
  for (auto _ : state) benchmark::DoNotOptimize(linearForcedResponse(h, c.loads, 1.0, /*keep_lines=*/false));
  state.SetLabel("4000 lines x 5 outputs, RMS only (an objective evaluation)");
}
BENCHMARK(BM_LinearisedRmsOnly)->Unit(benchmark::kMicrosecond);

void BM_DriveModelConstruction(benchmark::State& state) {
  const auto& c = referenceCase();
  DriveParameters d = c.model.drive();
  int k = 0;
  for (auto _ : state) {
    // A coupling frequency other than the model's on every call: k_a is recalibrated.
    d.coupling_frequency_hz = 22.5 * (1.0 + 1e-9 * (1 + k++ % 2));
    benchmark::DoNotOptimize(c.model.withDrive(d));
  }
  state.SetLabel("torsion modes + k_a calibration (a new design point)");
}
BENCHMARK(BM_DriveModelConstruction)->Unit(benchmark::kMicrosecond);

void BM_DriveModelNewDamping(benchmark::State& state) {
  const auto& c = referenceCase();
  DriveParameters d = c.model.drive();
  int k = 0;
  for (auto _ : state) {
    d.guidance_damping_degree = 0.1 * (1.0 + 1e-3 * (k++ % 2));
    benchmark::DoNotOptimize(c.model.withDrive(d));
  }
  state.SetLabel("withDrive, damping only: modes and k_a kept");
}
BENCHMARK(BM_DriveModelNewDamping)->Unit(benchmark::kMicrosecond);

void BM_StationaryRegimes(benchmark::State& state) {
  const auto& c = referenceCase();
  for (auto _ : state) benchmark::DoNotOptimize(stationaryRegimes(c.model));
}
BENCHMARK(BM_StationaryRegimes)->Unit(benchmark::kMicrosecond);

// The converter-fed drive of the reference set on a wet rail (mu_s 0.30), its models and loads
// built once (the tests' ConverterCase).
struct WetConverterCase : ConverterCase {
  LoadLinesAtSpeed rough = loads();
  WetConverterCase() : ConverterCase(wetConverterCase(0.30)) {}
};

const WetConverterCase& converterCase() {
  static const WetConverterCase c;
  return c;
}

void BM_CampbellDiagram(benchmark::State& state) {
  const auto& c = converterCase();
  const CampbellOptions o;  // 5..120 km/h, 200 speeds
  std::size_t crossings = 0;
  for (auto _ : state) {
    const CampbellDiagram g = campbellDiagram(c.base, c.motor, c.demand(1.0), TorqueHarmonics::fromTable(c.t), o);
    crossings = g.crossings.size();
    benchmark::DoNotOptimize(g);
  }
  state.SetLabel("wet mu_s 0.30, 200 speeds (regime + eigen-solution + 2 harmonic responses each), " +
                 std::to_string(crossings) + " crossings by bisection to 1e-7 m/s");
}
BENCHMARK(BM_CampbellDiagram)->Unit(benchmark::kMillisecond);

void BM_StartUp60s(benchmark::State& state) {
  const auto& c = converterCase();
  StartUpOptions o;  // rough rails, harmonics, anti-slip on; RK4 at 2.5e-4 s
  o.target_speed_m_s = 150.0 / 3.6;  // not reached in 60 s
  o.max_duration_s = 60.0;
  double reached = 0;
  for (auto _ : state) {
    const StartUpResult r = startUp(c.base, c.motor, c.demand(1.4), ControlParameters::fromTable(c.t),
                                    TorqueHarmonics::fromTable(c.t), TrainParameters::fromTable(c.t), c.rough, o);
    reached = r.outputs.final_speed_m_s;
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel("wet mu_s 0.30, demand 1.4 C_n: 240000 RK4 steps, 15 load records, to " +
                 std::to_string(static_cast<int>(reached * 3.6)) + " km/h");
}
BENCHMARK(BM_StartUp60s)->Unit(benchmark::kMillisecond);

}  // namespace
