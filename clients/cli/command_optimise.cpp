// wheelset optimise: design optimisation of the drive (Ipopt), thin front-end over
// wheelset/optimiser/design_optimisation.hpp.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "local_budget.hpp"
#include "wheelset/optimiser/work_estimate.hpp"
#include "case_options.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "design_options.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "remote_design.hpp"
#include "wheelset/optimiser/design_report.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

// The same problem as a server job, watched with the same progress line; the job's events
// become the history.
optimiser::DesignResult optimiseOnServer(const Args& a, const optimiser::DesignProblem& p, const optimiser::DesignOptions& o,
                                         ProgressLine& line) {
  RemoteClient client = RemoteClient::fromArgs(a);
  v1::JobRequest request;
  *request.mutable_optimisation() = toRequest(p, o);
  const v1::Job job = client.startJob(request);
  std::vector<optimiser::NlpProgress> history;
  const v1::Job done = client.watch(job.job_id(), [&](const v1::JobEvent& e) {
    if (e.iteration() > 0 || e.start() > 0 || !e.current_point().empty()) {
      history.push_back(toProgress(e, p));
      o.nlp.progress(history.back());
    } else {
      line.update(job.job_id() + " " + describeEvent(e));
    }
  }, /*fail_on_unsuccessful=*/false);
  if (done.state() != v1::JOB_STATE_SUCCEEDED && !done.result().has_optimisation())
    throw RemoteError(kExitJobFailed, "job " + done.job_id() + " " + stateName(done.state()) + ": " + done.error_message());
  return fromResult(done.result().optimisation(), std::move(history));
}

}  // namespace

int runOptimise(const std::vector<std::string>& argv) {
  std::set<std::string> opts = caseOptionNames();
  opts.insert({"variable", "objective", "scenario", "aggregate", "constraint", "starts", "seed-starts", "threads",
               "max-iterations", "tolerance", "pads", "out"});
  for (const auto& o : remoteOptionNames()) opts.insert(o);
  std::set<std::string> flags = caseFlagNames();
  flags.insert("no-time-check");
  const Args a(argv, opts, flags, {"variable", "scenario", "constraint"});
  // The reference design problem over the given case (its pads and operating point are the
  // scenarios'); --pads keeps the objective scenario of those pads only.
  const AnalysisCase base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  optimiser::DesignProblem p = optimiser::DesignProblem::reference(base);
  if (a.has("pads")) {
    const PadPreset pads = parsePadPreset(a.text("pads", ""), "--pads");
    std::erase_if(p.scenarios, [&](const optimiser::Scenario& s) {
      return s.in_objective && s.analysis_case.pads != pads;
    });
    for (auto& c : p.constraints)  // the deflection does not depend on the pads
      if (c.scenario == optimiser::DesignProblem::kRigidScenario) c.scenario = p.scenarios.front().name;
  }
  if (!a.values("variable").empty()) {
    p.variables.clear();
    for (const auto& text : a.values("variable")) {
      const optimiser::StudyVariable v = parseVariable(text);
      p.variables.push_back({v.name, v.lower, v.upper, std::nullopt});
    }
  }
  if (!a.values("scenario").empty()) {
    p.scenarios.clear();
    p.constraints.clear();  // the reference's are set at the reference's scenarios
    for (const auto& text : a.values("scenario")) p.scenarios.push_back(parseScenario(text, base));
  }
  p.objective = parseCaseOutput(a.text("objective", "traction_force_rms_n"), "--objective");
  const std::string agg = a.text("aggregate", "mean");
  if (agg != "mean" && agg != "worst") throw ValidationError("--aggregate", "'" + agg + "'", "--aggregate is mean or worst");
  p.aggregation = agg == "mean" ? optimiser::Aggregation::kWeightedMean : optimiser::Aggregation::kWorstCase;
  for (const auto& text : a.values("constraint")) p.constraints.push_back(parseConstraint(text));
  optimiser::DesignOptions o;
  o.threads = a.integer("threads", 0);
  o.time_recheck = !a.flag("no-time-check");
  o.nlp.starts = a.integer("starts", 1);
  o.nlp.seed = static_cast<std::uint64_t>(a.integer("seed-starts", 1));
  o.nlp.max_iterations = a.integer("max-iterations", o.nlp.max_iterations);
  o.relative_tolerance = a.number("tolerance", o.relative_tolerance);  // relative to the reference objective
  ProgressLine line("optimise");
  double best = std::numeric_limits<double>::infinity();
  o.nlp.progress = [&](const optimiser::NlpProgress& g) {
    best = std::min(best, g.objective);
    char buf[256];
    std::snprintf(buf, sizeof buf, "start %d iteration %d, objective %.6g, best %.6g, %d evaluations (%.0f/s)",
                  g.start, g.iteration, g.objective, best, g.evaluations, g.evaluations_per_second);
    line.update(buf);
    return true;
  };
  if (!a.has("server")) checkLocalBudget(optimiser::estimateDesign(p, o), "this optimisation");
  const optimiser::DesignResult r = a.has("server") ? optimiseOnServer(a, p, o, line) : optimiser::optimiseDesign(p, o);
  line.finish();
  nlohmann::json j = optimiser::designJson(p, r);
  j["wall_time_s"] = line.elapsedSeconds();
  j["threads"] = optimiser::resolveThreads(o.threads);
  if (a.has("out")) {
    // The JSON document also to a file, so that a run can print the table and keep the result.
    std::ofstream f(a.text("out", ""));
    if (!f) throw ValidationError("--out", "'" + a.text("out", "") + "'", "--out is a writable file");
    f << j.dump(2) << '\n';
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("optimise %s (%s over %zu objective scenario(s), %zu constraint(s)): %s after %d iterations, %d case "
                "evaluations, %.2f s\n",
                info(p.objective).name, agg.c_str(), p.objectiveScenarios().size(), r.constraints.size(),
                optimiser::toString(r.status).data(), r.iterations, r.evaluations, line.elapsedSeconds());
    std::cout << optimiser::designText(p, r);
  }
  const bool ok = r.status == optimiser::NlpStatus::kSolved || r.status == optimiser::NlpStatus::kAcceptable;
  return ok ? 0 : 3;
}

}  // namespace wheelset::cli
