// wheelset study: a full-factorial grid or a Latin-hypercube sample of cases over any numeric
// case field or parameter key, any named outputs, evaluated in parallel; CSV + JSON.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "case_options.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "design_options.hpp"
#include "progress_line.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/validation.hpp"

namespace wheelset::cli {

int runStudy(const std::vector<std::string>& argv) {
  std::set<std::string> opts = caseOptionNames();
  opts.insert({"variable", "outputs", "design", "samples", "seed-samples", "threads", "pads"});
  const Args a(argv, opts, caseFlagNames(), {"variable"});
  AnalysisCase base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  if (a.has("pads")) base.pads = parsePadPreset(a.text("pads", ""), "--pads");
  optimiser::StudySpec s;
  s.base = base;
  for (const auto& text : a.values("variable")) s.variables.push_back(parseVariable(text));
  if (s.variables.empty()) throw ValidationError("--variable", "(missing)", "at least one --variable NAME=LO:HI[:LEVELS]");
  std::stringstream list(a.text("outputs", "traction_force_rms_n,stability_margin_per_s"));
  for (std::string name; std::getline(list, name, ',');) s.outputs.push_back(parseCaseOutput(name, "--outputs"));
  s.design = optimiser::parseStudyDesign(a.text("design", "grid"), "--design");
  s.samples = a.integer("samples", s.samples);
  s.seed = static_cast<std::uint64_t>(a.integer("seed-samples", 1));
  s.threads = a.integer("threads", 0);
  ProgressLine line("study");
  const optimiser::StudyResult r = optimiser::runStudy(s, [&](std::size_t done, std::size_t total) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%zu / %zu cases (%.0f/s)", done, total, done / std::max(1e-9, line.elapsedSeconds()));
    line.update(buf, done == total);
  });
  line.finish();
  const std::string path = outputFile(a, "study.csv");
  optimiser::writeStudyCsv(path, s, r);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : r.rows) {
    nlohmann::json o;
    for (std::size_t i = 0; i < s.variables.size(); ++i) o[s.variables[i].name] = row.inputs[i];
    if (row.outcome.ok) {
      for (const auto& [k, v] : row.outcome.values) o[k] = v;
    } else {
      o["error"] = row.outcome.error;
    }
    rows.push_back(o);
  }
  const nlohmann::json j = {{"case", base.toJson()}, {"design", std::string(optimiser::toString(s.design))},
                            {"cases", r.rows.size()}, {"failed", r.failed}, {"csv", path},
                            {"wall_time_s", line.elapsedSeconds()}, {"threads", optimiser::resolveThreads(s.threads)},
                            {"rows", rows}};
  if (a.flag("json")) std::cout << j.dump(2) << '\n';
  else std::printf("study (%s): %zu cases, %d failed, %.2f s -> %s\n", optimiser::toString(s.design).data(), r.rows.size(),
                   r.failed, line.elapsedSeconds(), path.c_str());
  return 0;
}

}  // namespace wheelset::cli
