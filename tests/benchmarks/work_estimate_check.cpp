// The work-budget estimator (case/work_estimate.hpp, optimiser/work_estimate.hpp) against
// measurement: each piece of work over the range the server's default limits allow runs in a
// child process of its own (fork), whose CPU time and peak resident memory wait4 reports; the
// estimate is computed first, from the same request, without any work. A benchmark program, not a
// test (the figures depend on the machine): run it by hand, the README keeps its table.
//
// usage: build/tests/work_estimate_check [--quick] [TEXT] (TEXT: only the runs whose label contains it)
// Memory is compared above the baseline of a child that does nothing; below kMinComparedBytes
// (the allocator's and the loader's own variation) and kMinComparedSeconds (start-up noise) a
// ratio says nothing and is not counted.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "wheelset/case/work_estimate.hpp"
#include "wheelset/numerics/allocator_tuning.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/optimiser/work_estimate.hpp"

namespace {

using namespace wheelset;
using namespace wheelset::optimiser;

constexpr double kMinComparedBytes = 8e6;
constexpr double kMinComparedSeconds = 0.05;

struct Measured {
  double cpu_s = 0, peak_bytes = 0;
};

// Runs `work` in a child; its CPU time and maximum resident set.
Measured inChild(const std::function<void()>& work) {
  const pid_t pid = fork();
  if (pid == 0) {
    try {
      work();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "work failed: %s\n", e.what());
      _exit(1);
    }
    _exit(0);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::fprintf(stderr, "child failed\n");
  Measured m;
  m.cpu_s = usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 + usage.ru_stime.tv_sec + usage.ru_stime.tv_usec * 1e-6;
  m.peak_bytes = usage.ru_maxrss * 1024.0;
  return m;
}

struct Run {
  std::string label;
  std::function<WorkEstimate()> estimate;
  std::function<void()> work;
  bool large = false;  // left out by --quick
};

AnalysisCase withSet(std::initializer_list<std::pair<const char*, double>> fields) {
  AnalysisCase c;
  c.pads = PadPreset::kElastic;
  for (const auto& [k, v] : fields) c.set(k, v);
  return c;
}

Run analysis(std::string label, AnalysisKind k, AnalysisCase c, std::map<std::string, std::string> options, bool large = false) {
  const AnalysisOptions o(std::move(options), "--");
  return {std::move(label), [=] { return estimateAnalysis(k, c, o); }, [=] { (void)runAnalysis(k, c, o); }, large};
}

Run study(std::string label, StudySpec s, bool large = false) {
  return {std::move(label), [=] { return estimateStudy(s); }, [=] { (void)runStudy(s); }, large};
}

StudySpec stiffnessStudy(int levels, CaseOutput output, int crown_levels = 1) {
  StudySpec s;
  s.variables = {{"guidance_stiffness_n_m", 5e6, 60e6, levels}};
  if (crown_levels > 1) s.variables.push_back({"crown_position_m", 0.55, 1.1, crown_levels});
  s.outputs = {output};
  return s;
}

// `wheelset hopf`'s regime: 2 x the adhesion-limit creepage at the reference case's mu_s.
AnalysisCase hopfRegime() {
  AnalysisCase c = withSet({});
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = 2.0;
  c.static_friction = 0.2958472953407431;  // the adhesion-limit case's (the hopf command's)
  return c;
}

std::map<std::string, std::string> bifurcationOptions(std::map<std::string, std::string> more) {
  std::map<std::string, std::string> o = {{"parameter", "coupling_damping_degree"}, {"from", "0.05"}, {"to", "0"}};
  o.insert(more.begin(), more.end());
  return o;
}

std::vector<Run> runs() {
  using K = AnalysisKind;
  const CaseOutput lin = CaseOutput::kTractionForceRms, time = CaseOutput::kTractionForceRmsTime;
  return {
      analysis("forced time 30 s", K::kForced, withSet({}), {{"method", "time"}}),
      analysis("forced time 120 s", K::kForced, withSet({{"duration_s", 120}}), {{"method", "time"}}),
      analysis("forced time 480 s", K::kForced, withSet({{"duration_s", 480}}), {{"method", "time"}}, true),
      analysis("forced time 2000 s (Bluestein spectra)", K::kForced, withSet({{"duration_s", 2000}}), {{"method", "time"}}, true),
      {"evaluate time domain 2000 s", [] { return estimateEvaluation(withSet({{"duration_s", 2000}}), {CaseOutput::kTractionForceRmsTime}); },
       [] { (void)CaseEvaluator().evaluate(withSet({{"duration_s", 2000}}), {CaseOutput::kTractionForceRmsTime}); }, true},
      analysis("forced time 30 s, step 1e-4 s", K::kForced, withSet({{"time_step_s", 1e-4}}), {{"method", "time"}}),
      analysis("forced linear, df 0.25 Hz", K::kForced, withSet({}), {{"method", "linear"}}),
      analysis("forced linear, df 0.01 Hz", K::kForced, withSet({{"line_spacing_hz", 0.01}}), {{"method", "linear"}}, true),
      analysis("spectra, df 0.25 Hz", K::kSpectra, withSet({}), {}),
      analysis("spectra, df 0.01 Hz", K::kSpectra, withSet({{"line_spacing_hz", 0.01}}), {}, true),
      analysis("forces 40 s at 10 kHz (FFT)", K::kForces, withSet({}), {{"duration", "40"}}),
      analysis("forces 5.5 s at 10 kHz (phasors)", K::kForces, withSet({}), {{"duration", "5.5"}}),
      analysis("frf 4000 points", K::kFrf, withSet({}), {}),
      analysis("frf 20000 points", K::kFrf, withSet({}), {{"points", "20000"}}, true),
      analysis("receptance exact bending 2000", K::kReceptance, withSet({}), {{"model", "bending"}, {"method", "exact"}}),
      analysis("receptance exact bending 20000", K::kReceptance, withSet({}),
               {{"model", "bending"}, {"method", "exact"}, {"points", "20000"}}, true),
      analysis("free motion 20 s", K::kFreeMotion, withSet({}), {}),
      analysis("free motion 80 s", K::kFreeMotion, withSet({}), {{"duration", "80"}}, true),
      study("study 64 linear cases (k_y x b)", stiffnessStudy(8, lin, 8)),
      study("study 400 linear cases (k_y x b)", stiffnessStudy(20, lin, 20), true),
      study("study 8 time-domain cases", stiffnessStudy(8, time)),
      study("study 32 time-domain cases", stiffnessStudy(32, time), true),
      // The converter-fed drive (issue 17): the motor family, the Campbell diagram, the start-up
      // (to 70 km/h from 5: neither run reaches it within its max-duration, so each runs it all).
      analysis("motor, Fig. 47 family (5 x 201)", K::kMotor, withSet({}), {}),
      analysis("motor 20 x 10000 points", K::kMotor, withSet({}),
               {{"supply-frequency", "5,10,15,20,25,30,35,40,45,50,55,60,65,70,75,80,85,90,95,100"}, {"points", "10000"}}, true),
      analysis("campbell 200 speeds", K::kCampbell, withSet({}), {}),
      analysis("campbell 2000 speeds", K::kCampbell, withSet({}), {{"speeds", "1.389:33.33:2000"}}, true),
      analysis("start-up 10 s", K::kStartUp, withSet({}), {{"max-duration", "10"}}),
      analysis("start-up 120 s", K::kStartUp, withSet({}), {{"max-duration", "120"}, {"to-speed", "33"}}, true),
      // The bifurcation diagram on `wheelset hopf`'s regime (kappa 2 at the reference mu_s), in the
      // coupling damping degree: the Hopf point's cycle branch; the default 400 points, and a second
      // parameter (the creepage ratio: no fast path, each point resolves the operating point).
      analysis("bifurcation 100 points", K::kBifurcation, hopfRegime(), bifurcationOptions({{"points", "100"}})),
      analysis("bifurcation 400 points, 800 steps", K::kBifurcation, hopfRegime(),
               bifurcationOptions({{"steps-per-period", "800"}}), true),
      analysis("bifurcation 40 points, 2nd: kappa", K::kBifurcation, hopfRegime(),
               bifurcationOptions({{"points", "40"}, {"second", "creepage_ratio"}, {"second-range", "2:2.6"}})),
  };
}

}  // namespace

int main(int argc, char** argv) {
  wheelset::tuneAllocatorForLargeResults();  // as the server and the command line run
  bool quick = false;
  std::string only;  // a part of the labels to run (all when empty)
  for (int i = 1; i < argc; ++i) (std::strcmp(argv[i], "--quick") == 0 ? (void)(quick = true) : (void)(only = argv[i]));
  const Measured baseline = inChild([] {});
  std::printf("baseline child: %.1f MiB resident\n", baseline.peak_bytes / 1048576.0);
  std::printf("%-36s %10s %10s %6s   %10s %10s %6s\n", "work", "cpu s", "est. s", "ratio", "peak MiB", "est. MiB", "ratio");
  double worst = 1;
  for (const Run& r : runs()) {
    if ((quick && r.large) || r.label.find(only) == std::string::npos) continue;
    const WorkEstimate e = r.estimate();
    const Measured m = inChild(r.work);
    const double extra = std::max(0.0, m.peak_bytes - baseline.peak_bytes);
    const bool time_counts = std::max(m.cpu_s, e.cpu_seconds) >= kMinComparedSeconds;
    const bool memory_counts = std::max(extra, e.peak_bytes) >= kMinComparedBytes;
    const double tr = m.cpu_s / e.cpu_seconds, mr = extra / e.peak_bytes;
    if (time_counts) worst = std::max({worst, tr, 1 / tr});
    if (memory_counts) worst = std::max({worst, mr, 1 / mr});
    std::printf("%-36s %10.3f %10.3f %6s   %10.1f %10.1f %6s   (driver %s)\n", r.label.c_str(), m.cpu_s, e.cpu_seconds,
                time_counts ? std::to_string(tr).substr(0, 5).c_str() : "-", extra / 1048576.0, e.peak_bytes / 1048576.0,
                memory_counts ? std::to_string(mr).substr(0, 5).c_str() : "-", e.driver.c_str());
  }
  std::printf("largest factor between measured and estimated: %.2f (the estimator's goal: within 2)\n", worst);
  return 0;
}
