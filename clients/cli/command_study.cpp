// wheelset study: a full-factorial grid or a Latin-hypercube sample of cases over any numeric
// case field or parameter key, any named outputs, evaluated in parallel; CSV + JSON.
#include <cstdio>
#include <iostream>

#include "local_budget.hpp"
#include "wheelset/optimiser/work_estimate.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "remote_design.hpp"
#include "study_options.hpp"
#include "study_output.hpp"
#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::cli {

namespace {

// The same study as a server job; its events drive the same progress line.
optimiser::StudyResult studyOnServer(const Args& a, const optimiser::StudySpec& s, const optimiser::BatchProgress& progress) {
  RemoteClient client = RemoteClient::fromArgs(a);
  v1::JobRequest request;
  *request.mutable_study() = toRequest(s);
  const v1::Job job = client.startJob(request);
  const v1::Job done = client.watch(job.job_id(), [&](const v1::JobEvent& e) {
    if (e.evaluations_total() > 0)
      progress(static_cast<std::size_t>(e.evaluations_done()), static_cast<std::size_t>(e.evaluations_total()));
  });
  return fromResult(done.result().study());
}

}  // namespace

void printStudy(const Args& a, const optimiser::StudySpec& s, const optimiser::StudyResult& r, double wall_time_s) {
  const std::string path = outputFile(a, "study.csv");
  optimiser::writeStudyCsv(path, s, r);
  nlohmann::json j = studyJson(s, r, path);
  j["wall_time_s"] = wall_time_s;
  j["threads"] = optimiser::resolveThreads(s.threads);
  if (a.flag("json")) std::cout << j.dump(2) << '\n';
  else std::printf("study (%s): %zu cases, %d failed, %.2f s -> %s\n", optimiser::toString(s.design).data(), r.rows.size(),
                   r.failed, wall_time_s, path.c_str());
  for (const std::string& w : optimiser::studyWarnings(s, r)) std::cerr << "warning: " << w << '\n';
}

int runStudy(const std::vector<std::string>& argv) {
  std::set<std::string> options = studyOptionNames();
  for (const auto& o : remoteOptionNames()) options.insert(o);
  const Args a(argv, options, studyFlagNames(), {"variable"});
  const optimiser::StudySpec s = studySpecFromArgs(a);
  ProgressLine line("study");
  const auto progress = [&](std::size_t done, std::size_t total) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%zu / %zu cases (%.0f/s)", done, total, done / std::max(1e-9, line.elapsedSeconds()));
    line.update(buf, done == total);
  };
  if (!a.has("server")) checkLocalBudget(optimiser::estimateStudy(s), "this study");
  const optimiser::StudyResult r = a.has("server") ? studyOnServer(a, s, progress) : optimiser::runStudy(s, progress);
  line.finish();
  printStudy(a, s, r, line.elapsedSeconds());
  return 0;
}

}  // namespace wheelset::cli
