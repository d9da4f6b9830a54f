#include "job_runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <thread>

#include "analysis_translate.hpp"
#include "evaluation.hpp"
#include "mpi_study.hpp"
#include "report_message.hpp"
#include "translate.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/progress.hpp"
#include "wheelset/optimiser/calibration_report.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/optimiser/identification_report.hpp"

namespace wheelset::server {

namespace {

// Cases per chunk of a study: one progress event per chunk (a cancel stops a chunk inside its
// cases, through the job's token). Linearised cases take milliseconds: 2 per core keeps the
// per-chunk overhead (each chunk starts its evaluators afresh) small. A time-domain case takes
// about a tenth of a second: one per core, so that progress comes often.
std::size_t studyChunk(const std::vector<CaseOutput>& outputs, int threads) {
  const int cores = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const bool time_domain = std::any_of(outputs.begin(), outputs.end(), [](CaseOutput o) {
    return o >= CaseOutput::kTractionForceRmsTime && o <= CaseOutput::kFrictionWheel2RmsTime;  // contiguous
  });
  return static_cast<std::size_t>(time_domain ? cores : std::max(4, 2 * cores));
}

void fillCaseResult(v1::CaseResult* out, const Evaluated& e) {
  out->set_ok(e.ok);
  out->set_error(e.error);
  for (const auto& [k, v] : e.values) (*out->mutable_values())[k] = v;
  out->set_case_json(e.case_json);
  out->set_cached(e.cached);
}

// A study on the configured MPI launch command: one event when it starts and one when its rows
// are back (the ranks report nothing in between); the evaluation cache is not consulted.
v1::JobResult runStudyOnMpi(const optimiser::StudySpec& spec, std::size_t cases, const JobContext& ctx) {
  v1::JobEvent started;
  started.set_evaluations_total(static_cast<std::int64_t>(cases));
  started.set_message("on MPI: " + ctx.mpi_study_command);
  ctx.progress(started);
  const optimiser::StudyResult r = runMpiStudy(ctx.mpi_study_command, spec, ctx.threads, ctx.cancelled);
  v1::JobResult result;
  auto* study = result.mutable_study();
  for (const auto& row : r.rows) {
    auto* out = study->add_rows();
    for (double x : row.inputs) out->add_inputs(x);
    Evaluated e;
    e.ok = row.outcome.ok;
    e.error = row.outcome.error;
    e.values = row.outcome.values;
    const optimiser::StudyExpansion x = optimiser::expandStudy(spec, {row.inputs});
    if (!x.cases.empty()) e.case_json = x.cases.front().toJson().dump();  // none: the row's error says why
    fillCaseResult(out->mutable_result(), e);
  }
  study->set_failed(r.failed);
  if (!r.rows.empty()) {
    v1::JobEvent done;
    done.set_evaluations_done(static_cast<std::int64_t>(cases));
    done.set_evaluations_total(static_cast<std::int64_t>(cases));
    ctx.progress(done);
  }
  return result;
}

}  // namespace

v1::JobResult runStudy(const v1::StartStudyRequest& r, const JobContext& ctx) {
  optimiser::StudySpec spec = toStudySpec(r);
  const auto points = optimiser::studyPoints(spec);
  if (!ctx.mpi_study_command.empty() && mpiCanRun(spec)) return runStudyOnMpi(spec, points.size(), ctx);
  v1::JobResult result;
  auto* study = result.mutable_study();
  const std::size_t chunk = studyChunk(spec.outputs, ctx.threads);
  for (std::size_t begin = 0; begin < points.size(); begin += chunk) {
    if (ctx.cancelled()) break;
    const std::size_t end = std::min(points.size(), begin + chunk);
    const optimiser::StudyExpansion x = optimiser::expandStudy(spec, points, begin, end);
    std::vector<Evaluated> evaluated;
    try {
      evaluated = x.inRowOrder(evaluateMany(*ctx.cache, x.cases, spec.outputs, ctx.threads));
    } catch (const CancelledError&) {
      (void)ctx.cancelled();  // records the stop; the rows done so far are the result
      break;
    }
    for (std::size_t k = begin; k < end; ++k) {
      auto* row = study->add_rows();
      for (double x : points[k]) row->add_inputs(x);
      fillCaseResult(row->mutable_result(), evaluated[k - begin]);
      if (!evaluated[k - begin].ok) study->set_failed(study->failed() + 1);
    }
    v1::JobEvent e;
    e.set_evaluations_done(static_cast<std::int64_t>(end));
    e.set_evaluations_total(static_cast<std::int64_t>(points.size()));
    ctx.progress(e);
  }
  return result;
}

v1::JobResult runForced(const v1::StartForcedRequest& r, const JobContext& ctx) {
  const ForcedSpec spec = toForcedSpec(r);
  v1::JobResult result;
  if (ctx.cancelled()) return result;
  const Evaluated e = evaluateOne(*ctx.cache, spec.analysis_case, spec.outputs);
  auto* f = result.mutable_forced();
  for (const auto& [k, v] : e.values) (*f->mutable_values())[k] = v;
  f->set_static_friction(e.static_friction);
  f->set_speed_m_s(e.speed_m_s);
  f->set_case_json(e.case_json);
  v1::JobEvent ev;
  ev.set_evaluations_done(1);
  ev.set_evaluations_total(1);
  ctx.progress(ev);
  return result;
}

// A fit's progress as a job event (identify, calibrate): its label, iteration, cost and
// evaluations; the fit stops at its next iteration once the job is cancelled.
namespace {

optimiser::FitMonitor fitEvents(const JobContext& ctx) {
  return [&ctx](const std::string& label, const optimiser::FitProgress& p) {
    v1::JobEvent e;
    e.set_iteration(p.iteration);
    e.set_objective(p.cost);
    e.set_evaluations_done(p.evaluations);
    e.set_message(label.empty() ? "least squares" : label);
    ctx.progress(e);
    return !ctx.cancelled();
  };
}

}  // namespace

// Any analysis of one case (e.g. forced in the time domain), the Hopf diagram, an identification
// or the calibration. A cancellation stops the fits at their next Ceres iteration (they keep the
// partial report) and the others inside their integrators and loops (no result).
// An analysis's progress as job events: per mille, at most one every half second (each is a
// row in the job store).
constexpr double kProgressScale = 1000;
constexpr double kAnalysisProgressInterval_s = 0.5;

v1::JobResult runAnalysisJob(const v1::StartAnalysisRequest& r, const JobContext& ctx) {
  const AnalysisSpec spec = toAnalysis(r);
  v1::JobResult result;
  if (ctx.cancelled()) return result;
  AnalysisReport report;
  if (spec.optimiser_analysis == optimiser::kHopfAnalysis)
    report = optimiser::hopfReport(spec.analysis_case, spec.options, ctx.threads);
  else if (spec.optimiser_analysis == optimiser::kIdentifyAnalysis)
    report = optimiser::identificationReport(spec.analysis_case, spec.measurements, spec.options, ctx.threads, fitEvents(ctx));
  else if (spec.optimiser_analysis == optimiser::kCalibrateAnalysis)
    report = optimiser::calibrationReport(spec.options, ctx.threads, fitEvents(ctx));
  else {
    // The analyses that report progress (the start-up) reach the job's events through the
    // library's ambient sink (numerics/progress.hpp), in per mille of their total.
    const ProgressScope progress(
        [&ctx](const Progress& p) {
          v1::JobEvent e;
          e.set_evaluations_done(std::llround(kProgressScale * std::min(1.0, p.done / p.total)));
          e.set_evaluations_total(static_cast<long long>(kProgressScale));
          e.set_message(p.message);
          ctx.progress(e);
        },
        kAnalysisProgressInterval_s);
    report = runAnalysis(spec.kind, spec.analysis_case, spec.options);
  }
  proto::toMessage(report, modelVersion(), result.mutable_analysis());
  v1::JobEvent ev;
  ev.set_evaluations_done(1);
  ev.set_evaluations_total(1);
  ctx.progress(ev);
  return result;
}


}  // namespace wheelset::server
