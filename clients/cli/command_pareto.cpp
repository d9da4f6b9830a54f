// wheelset pareto: the trade-off between two named outputs of the reference design problem (or
// one given by --variable/--scenario/--constraint as for optimise), by the epsilon-constraint
// method with Ipopt; thin front-end over wheelset/optimiser/pareto.hpp.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "case_options.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "design_message.hpp"
#include "design_options.hpp"
#include "local_budget.hpp"
#include "pareto_output.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "remote_design.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/pareto_report.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/optimiser/work_estimate.hpp"

namespace wheelset::cli {

namespace {

// The same front as a server job (an optimisation job with pareto options); its events drive the
// same progress line.
optimiser::ParetoResult paretoOnServer(const Args& a, const optimiser::ParetoSpec& spec, const optimiser::DesignOptions& o,
                                       ProgressLine& line) {
  RemoteClient client = RemoteClient::fromArgs(a);
  v1::JobRequest request;
  *request.mutable_optimisation() = toRequest(spec.problem, o);
  v1::ParetoOptions* p = request.mutable_optimisation()->mutable_pareto();
  p->set_versus(info(spec.versus).name);
  p->set_versus_scenario(spec.versus_scenario);
  p->set_points(spec.points);
  const v1::Job job = client.startJob(request);
  const v1::Job done = client.watch(job.job_id(), [&](const v1::JobEvent& e) {
    line.update(job.job_id() + " " + (e.message().empty() ? describeEvent(e) : e.message()),
                e.evaluations_total() > 0 && e.evaluations_done() == e.evaluations_total());
  });
  if (!done.result().optimisation().has_pareto())
    throw RemoteError(kExitJobFailed, "job " + done.job_id() + " " + stateName(done.state()) + ": " + done.error_message());
  return proto::fromMessage(done.result().optimisation().pareto());
}

}  // namespace

int runPareto(const std::vector<std::string>& argv) {
  std::set<std::string> opts = caseOptionNames();
  opts.insert({"variable", "objective", "versus", "points", "constraint", "threads", "max-iterations", "tolerance",
               "out-dir"});
  for (const auto& o : remoteOptionNames()) opts.insert(o);
  const Args a(argv, opts, caseFlagNames(), {"variable", "constraint"});
  const AnalysisCase base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  optimiser::ParetoSpec spec;
  spec.problem = optimiser::DesignProblem::reference(base);
  if (!a.values("variable").empty()) {
    spec.problem.variables.clear();
    for (const auto& text : a.values("variable")) {
      const optimiser::StudyVariable v = parseVariable(text);
      spec.problem.variables.push_back({v.name, v.lower, v.upper, std::nullopt});
    }
  }
  for (const auto& text : a.values("constraint")) spec.problem.constraints.push_back(parseConstraint(text));
  spec.problem.objective = parseCaseOutput(a.text("objective", "traction_force_rms_n"), "--objective");
  // --versus OUTPUT[@SCENARIO]
  const std::string versus = a.text("versus", "stability_margin_per_s");
  const auto at = versus.find('@');
  spec.versus = parseCaseOutput(versus.substr(0, at), "--versus");
  if (at != std::string::npos) spec.versus_scenario = versus.substr(at + 1);
  spec.points = a.integer("points", spec.points);
  optimiser::DesignOptions o;
  o.threads = a.integer("threads", 0);
  o.nlp.max_iterations = a.integer("max-iterations", o.nlp.max_iterations);
  o.relative_tolerance = a.number("tolerance", o.relative_tolerance);
  spec.validate();
  if (!a.has("server")) checkLocalBudget(optimiser::estimatePareto(spec, o), "this Pareto front");
  ProgressLine line("pareto");
  const auto progress = [&](const optimiser::ParetoPoint& p, int done, int total) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%d / %d points: %s %.6g at %s %.6g (%s)", done, total,
                  info(spec.problem.objective).name, p.objective, info(spec.versus).name, p.versus,
                  optimiser::toString(p.status).data());
    line.update(buf, done == total);
  };
  const optimiser::ParetoResult r =
      a.has("server") ? paretoOnServer(a, spec, o, line) : optimiser::paretoFront(spec, o, progress);
  line.finish();
  printPareto(a, spec, r, line.elapsedSeconds());
  return r.monotone ? 0 : 3;
}

}  // namespace wheelset::cli
