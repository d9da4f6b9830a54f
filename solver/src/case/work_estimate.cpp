#include "wheelset/case/work_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/numerics/any_length_fft.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

// Per-unit costs, measured on this machine (2-core AMD EPYC, virtualised; g++ 12 -O3) by
// tests/benchmarks/work_estimate_check, which prints measured against estimated for every kind
// of work over the range the server's default limits allow. Seconds are core-seconds.
//
// A case evaluation: parameter set, wheelset modes, operating point (root searches), drive.
constexpr double kCaseSeconds = 1.0e-3;
constexpr double kCaseBytes = 2.0e6;
// The vertical model and its loads per load line (receptances, contact forces, phasors); the
// full spectra (every output, the axle boxes too) cost more.
constexpr double kVerticalSecondsPerLine = 0.25e-6;
constexpr double kVerticalBytesPerLine = 400.0;
constexpr double kFullSpectraBytesPerLine = 250.0;
// The linearised drive response per line.
constexpr double kLinearSecondsPerLine = 0.05e-6;
constexpr double kLinearBytesPerLine = 5 * 16.0;  // the line spectra of 5 outputs, when kept
// RK4 time domain per step (three right-hand sides and the outputs) and per recorded step (the
// series of 5 outputs, their spectra and the FFT's work arrays).
constexpr double kRk4SecondsPerStep = 0.55e-6;
constexpr double kRecordBytesPerStep = 5 * 8.0;
// The outputs' amplitude spectra (the forced analysis): five FFTs of the record, n log2 n each,
// Bluestein's three transforms of twice the length where n has large prime factors
// (any_length_fft.hpp), and their work arrays per recorded step.
constexpr double kSpectrumSecondsPerSampleLog2 = 2.0e-9;
constexpr double kBluesteinFactor = 12.0;  // measured at 8e6 samples (memory-bound: 3 transforms of 2n)
constexpr double kSpectraBytesPerStep = 60.0;
constexpr double kBluesteinBytesPerStep = 96.0;
// The loads on the stage grid per sample (two wheels: load, creep-law terms, synthesis).
constexpr double kLoadBytesPerSample = 2 * (8.0 + 48.0) + 16.0;
// A report's numbers as built (vectors) and sent (protobuf), per cell; and what a report carries
// besides its tables (summary JSON with the case, comments).
constexpr double kReportSecondsPerCell = 80e-9;  // the numbers computed for the table and stored
constexpr double kReportBytesPerCell = 2 * 8.0;
constexpr double kResultBytesPerCell = 8.0;
constexpr double kReportFixedBytes = 16e3;
// Grids: a vertical FRF point (coupled solve, 5 outputs x 2 wheels x 2 excitations), a rail
// receptance point, a wheelset receptance point modal, exact torsion and exact bending.
constexpr double kFrfSecondsPerPoint = 1.5e-6;  // its 41 numbers included
constexpr int kFrfColumns = 41;
constexpr double kTrackSecondsPerPoint = 0.05e-6;
constexpr int kTrackColumns = 5;
constexpr double kModalReceptanceSecondsPerPoint = 0.1e-6;
constexpr double kExactTorsionSecondsPerPoint = 6e-6;
constexpr double kExactBendingSecondsPerPoint = 70e-6;
constexpr double kReceptanceBytesPerPoint = 500.0;  // the complex receptances per probe
constexpr int kReceptanceColumns = 13;  // frequency + 6 probes x amplitude, phase (bending both loads)
// Contact-force synthesis: an inverse FFT when the lines sit on the record's bins, else a
// phasor recursion per line and sample.
constexpr double kFftSecondsPerSample = 30e-9;
constexpr double kPhasorSecondsPerLineSample = 4.5e-9;
constexpr double kSynthesisBytesPerSample = 64.0;
// Free motion: Dormand-Prince, per simulated second (adaptive steps of ~0.1 ms on the reference
// drive) and per output sample (dense output of 9 states and 5 outputs).
constexpr double kFreeMotionSecondsPerSimulatedSecond = 0.5e-3;
constexpr double kFreeMotionBytesPerSample = 15 * 8.0;
constexpr int kFreeMotionColumns = 10;
// What the small analyses (modes, creep, stationary, stability, parameters) take at most.
constexpr double kSmallAnalysisSeconds = 20e-3;
// Campbell diagram: a controlled regime, its linearisation, eigenvalues and two harmonic
// responses per point (work_estimate_check, 2026-12-17, beside a build: 2000 speeds in 0.35 s,
// 0.16-0.17 ms a point); the crossings' bisections, from the default grid's 0.16 m/s to 1e-7 m/s,
// 21 points each, assumed 4 (the reference set has 2 dry, 3 wet at mu_s 0.30); 22 columns per
// speed. Measured against this: 200 speeds 0.046 s (estimate 0.071), 2000 speeds 0.35 s (0.40).
constexpr double kCampbellSecondsPerPoint = 0.18e-3;
constexpr double kCampbellCrossings = 4, kCampbellCrossingPoints = 21, kCampbellColumns = 22;
// Start-up: one RK4 step with controller, harmonics and rough-rail loads (2 us measured: 50 s at
// 2.5e-4 s in 0.4 s; work_estimate_check: 10 s in 0.12 s, 120 s in 1.1 s, with the loads' lines
// and the critical speeds' Campbell diagram); the recorded history is 16 columns of 8 B, kept
// twice (series and table); the loads' record of one load period on the RK4 stage grid, as the
// forced response's (kLoadBytesPerSample), twice: the current record lives while the next one is
// synthesised (8 MB at df 0.25 Hz, most of a short run's 10 MB measured).
constexpr double kStartUpSecondsPerStep = 2.5e-6;
constexpr double kStartUpColumns = 16, kStartUpBytesPerSample = 2 * 16 * 8;
constexpr double kStartUpSmoothLoadPeriod_s = 1.0;  // the record's period on smooth rails (start_up.cpp)
// The motor family: the torque of one point on the circuit and its table row (work_estimate_check:
// 20 curves x 10000 points in 0.033 s, 0.15 us a point; the generic 80 ns a report cell is 4x it).
constexpr double kMotorSecondsPerPoint = 0.15e-6;
// The bifurcation diagram (bifurcation_analysis.cpp; case/bifurcation.hpp): an equilibrium
// point of the branch (Newton with the exact Jacobian, the 9 x 9 eigenvalues, the model at the
// parameter: a damping degree takes the fast path, any other field resolves the operating point
// anew); a cycle point is a few Newton iterates, each a period of RK4 steps with the 9 + 81
// variational states plus the parameter column's two flows by central differences; a
// two-parameter curve point costs as a branch point times the augmented system's extra columns.
// The estimate assumes one Hopf point (the drive's first torsion mode is the one that loses
// stability in the reference sweeps) whose cycle branch runs --points cycles, +1 branch from a
// simulation (its free motion priced as free-motion's): a branch that reaches the parameter
// bound first costs less (work_estimate_check, 2026-12-17: 100 points 0.61 s measured, the
// branch ends at the bound after 64 cycles; 400 points at 800 steps 1.2 s, 64 cycles; 40 points
// with the creepage ratio as second parameter 1.4 s), and up to max_cycle_branches (4) Hopf
// points cost as many branches. Per cycle point 22 us per RK4 step measured (all its Newton
// iterates), 27 us modelled.
constexpr double kBifurcationSecondsPerEquilibrium = 0.2e-3;
constexpr double kBifurcationSecondsPerFieldModel = 1.0e-3;  // the operating point resolved anew
constexpr double kBifurcationSecondsPerVariationalStep = 4.0e-6;
constexpr double kBifurcationNewtonIterates = 4;
constexpr double kBifurcationCurveFactor = 4;                // a curve point over a branch point
constexpr double kBifurcationFreeMotionSeconds = 20;         // FreeMotionOptions{}.duration_s
constexpr double kBifurcationBytesPerCycle = 4e3;            // segment starts, multipliers, amplitudes
constexpr double kBifurcationEquilibriumColumns = 11, kBifurcationCycleColumns = 15, kBifurcationCurveColumns = 10;
// The coexistence margin (outputs of the bifurcation cost class, bifurcation.hpp): two
// equilibrium branches in the damping degrees from 0.5 to 0 (33 points each at their 0.02 step),
// and, where a Hopf point is subcritical, its cycle branch. Which Hopf points are is not known
// before the work: the estimate prices one cycle branch, as measured on the descending regime at
// creepage ratio 5, mu_s 0.29585, zeta_y 0.0119 (2026-12-17: 246 cycles of 1348 RK4 steps, the
// automatic steps per period, to the fold and back to 0; 8.4 s measured beside other work, 9.0 s
// modelled). Supercritical or no Hopf points take 5 ms: the estimate is then an upper bound.
constexpr double kCoexistenceEquilibria = 2 * 33;
constexpr double kCoexistenceCycles = 246, kCoexistenceStepsPerPeriod = 1348;
constexpr double kSmallAnalysisBytes = 4e6;

// A case result's size: per output (name and value), the resolved case's JSON (the reference
// case is 724 bytes) and per parameter override in it (key and value).
constexpr double kOutputResultBytes = 64.0;
constexpr double kCaseJsonBytes = 1024.0;
constexpr double kOverrideJsonBytes = 64.0;

// The physical memory the command line leaves to the system and itself.
constexpr double kLocalMemoryShare = 0.8;

bool timeDomain(CaseOutput o) {
  return o == CaseOutput::kTractionForceRmsTime || o == CaseOutput::kMotorTorqueRmsTime ||
         o == CaseOutput::kFrictionWheel1RmsTime || o == CaseOutput::kFrictionWheel2RmsTime ||
         o == CaseOutput::kCouplingTorqueRmsTime;
}
bool needsLoads(CaseOutput o) {
  switch (o) {
    case CaseOutput::kStabilityMargin:
    case CaseOutput::kReboundFrequency:
    case CaseOutput::kTorsionFrequency:
    case CaseOutput::kStationaryCreepage:
    case CaseOutput::kEfficiency:
    case CaseOutput::kStaticFriction:
    case CaseOutput::kSpeed:
    case CaseOutput::kCoexistenceMargin:
    case CaseOutput::kCoexistenceMarginCoupling:
    case CaseOutput::kCoexistenceMarginGuidance: return false;
    default: return true;
  }
}

double lineCount(const AnalysisCase& c) { return std::floor(c.max_frequency_hz / c.line_spacing_hz + 1e-9); }

WorkEstimate verticalLines(const AnalysisCase& c, const std::string& case_field, double bytes_per_line) {
  const double lines = lineCount(c);
  return {kVerticalSecondsPerLine * lines, bytes_per_line * lines, 0.0, case_field + ".line_spacing_hz"};
}

// The time-domain forced response of the case: RK4 steps, record and loads, and the outputs'
// spectra when they are asked for.
WorkEstimate timeDomainRun(const AnalysisCase& c, const std::string& case_field, bool spectra) {
  const ForcedResponseSize z = forcedResponseSize(caseTimeOptions(c), c.line_spacing_hz);
  const double n = static_cast<double>(z.recorded_steps);
  WorkEstimate e;
  e.cpu_seconds = kRk4SecondsPerStep * static_cast<double>(z.steps);
  e.peak_bytes = kRecordBytesPerStep * n + kLoadBytesPerSample * static_cast<double>(z.load_samples);
  if (spectra && n > 1) {
    const bool bluestein = usesBluestein(static_cast<std::size_t>(z.recorded_steps));
    e.cpu_seconds += kDriveOutputs * kSpectrumSecondsPerSampleLog2 * n * std::log2(n) * (bluestein ? kBluesteinFactor : 1.0);
    e.peak_bytes += (kSpectraBytesPerStep + (bluestein ? kBluesteinBytesPerStep : 0.0)) * n;
  }
  // A step shorter than the default multiplies the steps as the duration does: name both.
  e.driver = c.time_step_s < AnalysisCase{}.time_step_s ? case_field + ".duration_s or " + case_field + ".time_step_s"
                                                        : case_field + ".duration_s";
  return e;
}

// A report's tables: `cells` numbers built, sent and (by the caller) stored.
WorkEstimate reportCells(double cells, const std::string& driver) {
  return {kReportSecondsPerCell * cells, kReportBytesPerCell * cells + kReportFixedBytes,
          kResultBytesPerCell * cells + kReportFixedBytes, driver};
}

WorkEstimate small() { return {kSmallAnalysisSeconds, kSmallAnalysisBytes, kReportFixedBytes, ""}; }

double gridPoints(const AnalysisOptions& o, analyses::GridDefaults d) {
  return static_cast<double>(o.integer("points", d.points));
}

WorkEstimate estimateForced(const AnalysisCase& c, const AnalysisOptions& o, const std::string& case_field) {
  const std::string method = o.text("method", "both");
  const bool linear = method != "time", time = method != "linear";
  WorkEstimate e{kCaseSeconds, kCaseBytes, 0.0, ""};
  e = then(e, verticalLines(c, case_field, kVerticalBytesPerLine + (linear ? kLinearBytesPerLine : 0.0)));
  const double lines = lineCount(c);
  if (linear) {
    e.cpu_seconds += kLinearSecondsPerLine * lines;
    e = then(e, reportCells(6 * lines, case_field + ".line_spacing_hz"));
  }
  if (time) {
    const WorkEstimate run = timeDomainRun(c, case_field, /*spectra=*/true);
    const ForcedResponseSize z = forcedResponseSize(caseTimeOptions(c), c.line_spacing_hz);
    // Spectrum rows up to the highest load line; the history's first seconds.
    const double spectrum_rows = std::min(static_cast<double>(z.recorded_steps) / 2, c.max_frequency_hz * z.record_s);
    const double history_rows =
        std::min(static_cast<double>(z.recorded_steps), o.number("history", analyses::kForcedHistory_s) / z.step_s);
    WorkEstimate with_tables = run;
    with_tables.peak_bytes += kReportBytesPerCell * 6 * (spectrum_rows + history_rows);
    with_tables.cpu_seconds += kReportSecondsPerCell * 6 * (spectrum_rows + history_rows);
    with_tables.result_bytes = kResultBytesPerCell * 6 * (spectrum_rows + history_rows);
    // The linearised part's memory is freed by then: the peak is the larger one.
    const double before = e.peak_bytes;
    e = then(e, with_tables);
    e.peak_bytes = std::max(before, with_tables.peak_bytes + kCaseBytes + kVerticalBytesPerLine * lines);
  }
  return e;
}

WorkEstimate estimateForces(const AnalysisCase& c, const AnalysisOptions& o, const std::string& case_field) {
  const double rate = o.number("sample-rate", analyses::kForcesSampleRate_hz);
  const double duration = o.number("duration", analyses::kForcesDuration_s);
  const double samples = std::floor(rate * duration + 0.5), lines = lineCount(c);
  const double bins = duration * c.line_spacing_hz;
  const bool fft = std::abs(bins - std::round(bins)) <= 1e-9 * std::max(1.0, bins);
  WorkEstimate e = then({kCaseSeconds, kCaseBytes, 0, ""}, verticalLines(c, case_field, kVerticalBytesPerLine));
  WorkEstimate s{fft ? kFftSecondsPerSample * samples : kPhasorSecondsPerLineSample * lines * samples,
                 kSynthesisBytesPerSample * samples, 0.0, o.field("duration") + " x " + o.field("sample-rate")};
  s = then(s, reportCells(3 * samples, s.driver));
  s.peak_bytes += e.peak_bytes;
  return then(e, s);
}

WorkEstimate estimateReceptance(const AnalysisOptions& o) {
  const double points = gridPoints(o, analyses::kReceptanceGrid);
  const bool exact = o.text("method", "modal") == "exact";
  const bool bending = o.text("model", "torsion") == "bending";
  const double per_point = !exact ? kModalReceptanceSecondsPerPoint
                                  : bending ? kExactBendingSecondsPerPoint : kExactTorsionSecondsPerPoint;
  WorkEstimate e{per_point * points, kReceptanceBytesPerPoint * points, 0.0, o.field("points")};
  return then(then(small(), e), reportCells(kReceptanceColumns * points, o.field("points")));
}

WorkEstimate estimateFreeMotion(const AnalysisOptions& o) {
  const FreeMotionOptions d;
  const double duration = o.number("duration", d.duration_s);
  const double samples = duration * d.output_rate_hz;
  WorkEstimate e{kFreeMotionSecondsPerSimulatedSecond * duration, kFreeMotionBytesPerSample * samples, 0.0,
                 o.field("duration")};
  return then(then(small(), e), reportCells(kFreeMotionColumns * samples, o.field("duration")));
}

std::string humanSeconds(double s) {
  char b[64];
  if (s < 120) std::snprintf(b, sizeof b, "%.3g s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.3g min", s / 60);
  else std::snprintf(b, sizeof b, "%.3g h", s / 3600);
  return b;
}

std::string humanBytes(double b) {
  char t[64];
  if (b < 1e6) std::snprintf(t, sizeof t, "%.3g kB", b / 1e3);
  else if (b < 1e9) std::snprintf(t, sizeof t, "%.3g MB", b / 1e6);
  else std::snprintf(t, sizeof t, "%.3g GB", b / 1e9);
  return t;
}

}  // namespace

WorkEstimate then(const WorkEstimate& a, const WorkEstimate& b) {
  WorkEstimate e;
  e.cpu_seconds = a.cpu_seconds + b.cpu_seconds;
  e.peak_bytes = std::max(a.peak_bytes, b.peak_bytes);
  e.result_bytes = a.result_bytes + b.result_bytes;
  const bool b_costlier = b.cpu_seconds + b.peak_bytes * 1e-9 > a.cpu_seconds + a.peak_bytes * 1e-9;
  e.driver = (b_costlier && !b.driver.empty()) || a.driver.empty() ? b.driver : a.driver;
  return e;
}

WorkEstimate repeated(const WorkEstimate& one, double count, int concurrent) {
  WorkEstimate e = one;
  e.cpu_seconds *= count;
  e.peak_bytes *= std::max(1.0, std::min(count, static_cast<double>(concurrent)));
  e.result_bytes *= count;
  return e;
}

double machineMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size)
                               : std::numeric_limits<double>::infinity();
}

WorkLimits localLimits() {
  WorkLimits l;
  l.max_memory_bytes = kLocalMemoryShare * machineMemoryBytes();
  l.memory_flag = "the machine's memory";
  return l;
}

BudgetError::BudgetError(std::string budget, double estimate, double limit, std::string field, const std::string& message)
    : std::runtime_error(message), budget_(std::move(budget)), estimate_(estimate), limit_(limit), field_(std::move(field)) {}

void checkBudget(const WorkEstimate& e, const WorkLimits& l, const std::string& work) {
  for (double v : {e.cpu_seconds, e.peak_bytes, e.result_bytes})
    if (!std::isfinite(v) || v < 0)
      throw BudgetError("time", v, l.max_cpu_seconds, e.driver,
                        "Over budget. " + work + " cannot be estimated (" + formatValue(v) + "); change " + e.driver);
  const std::string change = e.driver.empty() ? "" : "; change " + e.driver;
  auto over = [&](const char* budget, double estimate, double limit, const std::string& shown, const std::string& limit_shown,
                  const std::string& flag) {
    throw BudgetError(budget, estimate, limit, e.driver,
                      "Over budget. " + work + " needs about " + shown + " (" + budget + " estimate " + formatValue(estimate) +
                          "), above the limit of " + limit_shown + (flag.empty() ? "" : " (" + flag + ")") + change);
  };
  if (e.cpu_seconds > l.max_cpu_seconds)
    over("time", e.cpu_seconds, l.max_cpu_seconds, humanSeconds(e.cpu_seconds) + " of computation",
         humanSeconds(l.max_cpu_seconds), l.cpu_flag);
  if (e.peak_bytes > l.max_memory_bytes)
    over("memory", e.peak_bytes, l.max_memory_bytes, humanBytes(e.peak_bytes) + " of memory", humanBytes(l.max_memory_bytes),
         l.memory_flag);
  if (e.result_bytes > l.max_result_bytes)
    over("result size", e.result_bytes, l.max_result_bytes, "a result of " + humanBytes(e.result_bytes),
         humanBytes(l.max_result_bytes), l.result_flag);
}

WorkEstimate estimateEvaluation(const AnalysisCase& c, const std::vector<CaseOutput>& outputs, const std::string& case_field) {
  WorkEstimate e{kCaseSeconds, kCaseBytes, 0.0, ""};
  const bool loads = std::any_of(outputs.begin(), outputs.end(), needsLoads);
  const bool time = std::any_of(outputs.begin(), outputs.end(), timeDomain);
  if (loads) {
    e = then(e, verticalLines(c, case_field, kVerticalBytesPerLine));
    e.cpu_seconds += kLinearSecondsPerLine * lineCount(c);
  }
  if (time) {
    WorkEstimate run = timeDomainRun(c, case_field, /*spectra=*/false);  // an output is an RMS
    run.peak_bytes += e.peak_bytes;  // the loads stay while the drive integrates
    e = then(e, run);
  }
  if (std::any_of(outputs.begin(), outputs.end(), [](CaseOutput o) { return info(o).cost == OutputCost::kBifurcation; })) {
    // A cycle point: Newton iterates of one period with its variational equations and the
    // parameter column's two flows (as the bifurcation analysis's).
    const double cycle = kBifurcationNewtonIterates * kCoexistenceStepsPerPeriod * kBifurcationSecondsPerVariationalStep *
                         (1.0 + 2.0 / 3.0);
    e = then(e, {kCoexistenceEquilibria * kBifurcationSecondsPerEquilibrium + kCoexistenceCycles * cycle,
                 kCoexistenceCycles * kBifurcationBytesPerCycle, 0.0,
                 "the coexistence_margin outputs (a continuation in both damping degrees per case)"});
  }
  // The resolved case travels with the values (not dumped here: a batch estimates 10 000 cases).
  e.result_bytes = kOutputResultBytes * static_cast<double>(outputs.size()) + kCaseJsonBytes +
                   kOverrideJsonBytes * static_cast<double>(c.overrides.size());
  return e;
}

WorkEstimate estimateAnalysis(AnalysisKind k, const AnalysisCase& c, const AnalysisOptions& o, const std::string& case_field) {
  switch (k) {
    case AnalysisKind::kForced: return estimateForced(c, o, case_field);
    case AnalysisKind::kSpectra: {
      WorkEstimate e = then({kCaseSeconds, kCaseBytes, 0, ""},
                            verticalLines(c, case_field, kVerticalBytesPerLine + kFullSpectraBytesPerLine));
      return then(e, reportCells(22 * lineCount(c), case_field + ".line_spacing_hz"));
    }
    case AnalysisKind::kForces: return estimateForces(c, o, case_field);
    case AnalysisKind::kFrf: {
      const double points = gridPoints(o, analyses::kFrfGrid);
      WorkEstimate table = reportCells(kFrfColumns * points, o.field("points"));
      table.cpu_seconds = kFrfSecondsPerPoint * points;  // the table's numbers are the solve's
      return then(small(), table);
    }
    case AnalysisKind::kTrack: {
      const double points = gridPoints(o, analyses::kTrackGrid);
      return then(then(small(), {kTrackSecondsPerPoint * points, 0.0, 0.0, o.field("points")}),
                  reportCells(kTrackColumns * points, o.field("points")));
    }
    case AnalysisKind::kReceptance: return estimateReceptance(o);
    case AnalysisKind::kFreeMotion: return estimateFreeMotion(o);
    case AnalysisKind::kModes:
    case AnalysisKind::kCreep:
    case AnalysisKind::kStationary:
    case AnalysisKind::kStability:
    case AnalysisKind::kParameters: return small();
    case AnalysisKind::kMotor: {
      const analyses::MotorFamilyOptions m = analyses::motorFamilyOptions(o);
      const double curves = m.supply_frequencies_hz.empty() ? std::size(analyses::kFig47SupplyFrequencies_hz) + 1.0
                                                            : static_cast<double>(m.supply_frequencies_hz.size());
      const std::string driver = o.has("points") ? o.field("points") : o.field("supply-frequency");
      WorkEstimate table = reportCells(analyses::kMotorTableColumns * m.points * curves, driver);
      table.cpu_seconds = kMotorSecondsPerPoint * m.points * curves;  // the table's numbers are the torques
      return then(small(), table);
    }
    case AnalysisKind::kCampbell: {
      const CampbellOptions co = analyses::campbellOptions(o);
      // The grid, and the crossings' bisections (about kCampbellCrossingPoints evaluations each).
      const double points = co.speeds + kCampbellCrossings * kCampbellCrossingPoints;
      const std::string driver = o.field("speeds");
      return then(then(small(), {kCampbellSecondsPerPoint * points, 0.0, 0.0, driver}),
                  reportCells(kCampbellColumns * co.speeds, driver));
    }
    case AnalysisKind::kBifurcation: {
      const BifurcationRequest r = analyses::bifurcationRequest(c, o);
      const double points = r.equilibria.max_points;
      const bool fast = r.parameter.find("damping_degree") != std::string::npos &&
                        (r.second.empty() || r.second.find("damping_degree") != std::string::npos);
      const double equilibrium = kBifurcationSecondsPerEquilibrium + (fast ? 0.0 : kBifurcationSecondsPerFieldModel);
      // A cycle point: Newton iterates of one period with its variational equations and the
      // parameter column's two flows (without them: a third of a variational step each).
      const double cycle = kBifurcationNewtonIterates * r.shooting.steps_per_period * kBifurcationSecondsPerVariationalStep *
                           (1.0 + 2.0 / 3.0);
      const double branches = 1.0 + (r.simulation_perturbation ? 1.0 : 0.0);
      const std::string driver = o.field("points") + " x " + o.field("steps-per-period");
      WorkEstimate run{points * equilibrium + branches * points * cycle, branches * points * kBifurcationBytesPerCycle, 0.0,
                       driver};
      if (r.simulation_perturbation)
        run.cpu_seconds += kFreeMotionSecondsPerSimulatedSecond * kBifurcationFreeMotionSeconds;
      double cells = points * kBifurcationEquilibriumColumns + branches * points * kBifurcationCycleColumns;
      if (!r.second.empty()) {
        // A Hopf curve per Hopf point and a fold curve per fold of cycles: as many as branches.
        run.cpu_seconds += kBifurcationCurveFactor * branches * points * (equilibrium + cycle);
        cells += 2 * branches * points * kBifurcationCurveColumns;
      }
      return then(then(small(), run), reportCells(cells, driver));
    }
    case AnalysisKind::kStartUp: {
      const StartUpOptions so = analyses::startUpOptions(c, o);
      const double steps = so.max_duration_s / so.time_step_s, samples = so.max_duration_s * so.output_rate_hz;
      const double load_period_s = so.rough_rails ? 1.0 / c.line_spacing_hz : kStartUpSmoothLoadPeriod_s;
      const double load_samples = 2.0 * load_period_s / so.time_step_s;
      WorkEstimate run{kStartUpSecondsPerStep * steps, kStartUpBytesPerSample * samples + 2 * kLoadBytesPerSample * load_samples,
                       0.0, o.field("max-duration")};
      if (so.rough_rails) run = then(verticalLines(c, case_field, kVerticalBytesPerLine), run);
      return then(then(small(), run), reportCells(kStartUpColumns * samples, o.field("max-duration")));
    }
  }
  return small();
}

}  // namespace wheelset
