// wheelset study: a full-factorial grid or a Latin-hypercube sample of cases over any numeric
// case field or parameter key, any named outputs, evaluated in parallel; CSV + JSON.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "progress_line.hpp"
#include "study_options.hpp"
#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::cli {

int runStudy(const std::vector<std::string>& argv) {
  const Args a(argv, studyOptionNames(), studyFlagNames(), {"variable"});
  const optimiser::StudySpec s = studySpecFromArgs(a);
  ProgressLine line("study");
  const optimiser::StudyResult r = optimiser::runStudy(s, [&](std::size_t done, std::size_t total) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%zu / %zu cases (%.0f/s)", done, total, done / std::max(1e-9, line.elapsedSeconds()));
    line.update(buf, done == total);
  });
  line.finish();
  const std::string path = outputFile(a, "study.csv");
  optimiser::writeStudyCsv(path, s, r);
  nlohmann::json j = studyJson(s, r, path);
  j["wall_time_s"] = line.elapsedSeconds();
  j["threads"] = optimiser::resolveThreads(s.threads);
  if (a.flag("json")) std::cout << j.dump(2) << '\n';
  else std::printf("study (%s): %zu cases, %d failed, %.2f s -> %s\n", optimiser::toString(s.design).data(), r.rows.size(),
                   r.failed, line.elapsedSeconds(), path.c_str());
  return 0;
}

}  // namespace wheelset::cli
