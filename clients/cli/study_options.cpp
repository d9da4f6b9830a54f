#include "study_options.hpp"

#include <sstream>

#include "case_options.hpp"
#include "design_options.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

std::set<std::string> studyOptionNames() {
  std::set<std::string> opts = caseOptionNames();
  opts.insert({"variable", "outputs", "design", "samples", "seed-samples", "threads", "pads"});
  return opts;
}

std::set<std::string> studyFlagNames() { return caseFlagNames(); }

optimiser::StudySpec studySpecFromArgs(const Args& a) {
  optimiser::StudySpec s;
  s.base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  if (a.has("pads")) s.base.pads = parsePadPreset(a.text("pads", ""), "--pads");
  for (const auto& text : a.values("variable")) s.variables.push_back(parseVariable(text));
  if (s.variables.empty()) throw ValidationError("--variable", "(missing)", "at least one --variable NAME=LO:HI[:LEVELS]");
  std::stringstream list(a.text("outputs", "traction_force_rms_n,stability_margin_per_s"));
  for (std::string name; std::getline(list, name, ',');) s.outputs.push_back(parseCaseOutput(name, "--outputs"));
  s.design = optimiser::parseStudyDesign(a.text("design", "grid"), "--design");
  s.samples = a.integer("samples", s.samples);
  s.seed = static_cast<std::uint64_t>(a.integer("seed-samples", 1));
  s.threads = a.integer("threads", 0);
  s.validate();
  return s;
}

nlohmann::json studyJson(const optimiser::StudySpec& s, const optimiser::StudyResult& r, const std::string& csv_path) {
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
  return {{"case", s.base.toJson()}, {"design", std::string(optimiser::toString(s.design))},
          {"cases", r.rows.size()},  {"failed", r.failed},
          {"csv", csv_path},         {"rows", rows},
          {"warnings", optimiser::studyWarnings(s, r)}};
}

}  // namespace wheelset::cli
