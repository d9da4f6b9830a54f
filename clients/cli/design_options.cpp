#include "design_options.hpp"

#include <sstream>

#include "args.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

double numberIn(const std::string& text, const std::string& option) {
  const Args one({"--" + option, text}, {option}, {});
  return one.number(option, 0.0);
}

}  // namespace

optimiser::StudyVariable parseVariable(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ValidationError("--variable", "'" + text + "'", "--variable is NAME=LO:HI or NAME=LO:HI:LEVELS");
  optimiser::StudyVariable v;
  v.name = text.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() != 2 && parts.size() != 3)
    throw ValidationError("--variable", "'" + text + "'", "--variable is NAME=LO:HI or NAME=LO:HI:LEVELS");
  v.lower = numberIn(parts[0], "variable");
  v.upper = numberIn(parts[1], "variable");
  if (parts.size() == 3) {
    const double levels = numberIn(parts[2], "variable");
    require(levels >= 1 && levels == static_cast<int>(levels), "--variable " + v.name + " levels", levels,
            "LEVELS is an integer >= 1");
    v.levels = static_cast<int>(levels);
  }
  return v;
}

optimiser::Scenario parseScenario(const std::string& text, const AnalysisCase& base) {
  optimiser::Scenario s;
  s.name = text;
  nlohmann::json j = base.toJson();
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ';');) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw ValidationError("--scenario", "'" + item + "'", "--scenario is FIELD=VALUE[;FIELD=VALUE...] of case fields");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "weight") {
      s.weight = numberIn(value, "scenario");
      continue;
    }
    if (key == "name") {
      s.name = value;
      continue;
    }
    if (key == "objective") {
      if (value != "true" && value != "false")
        throw ValidationError("--scenario objective", "'" + value + "'", "objective is true or false");
      s.in_objective = value == "true";
      continue;
    }
    // Numbers, booleans and null as JSON; anything else as text (pads=rigid).
    const nlohmann::json parsed = nlohmann::json::parse(value, nullptr, false);
    j[key] = parsed.is_discarded() || parsed.is_string() ? nlohmann::json(value) : parsed;
  }
  s.analysis_case = AnalysisCase::fromJson(j);
  return s;
}

optimiser::OutputBound parseConstraint(const std::string& full) {
  // OUTPUT<=VALUE[@SCENARIO]: at that scenario only.
  const auto at_scenario = full.find('@');
  const std::string text = full.substr(0, at_scenario);
  for (const char* op : {"<=", ">="}) {
    const auto at = text.find(op);
    if (at == std::string::npos) continue;
    optimiser::OutputBound b;
    if (at_scenario != std::string::npos) b.scenario = full.substr(at_scenario + 1);
    b.output = parseCaseOutput(text.substr(0, at), "--constraint");
    const double v = numberIn(text.substr(at + 2), "constraint");
    (std::string(op) == "<=" ? b.upper : b.lower) = v;
    return b;
  }
  throw ValidationError("--constraint", "'" + full + "'", "--constraint is OUTPUT<=VALUE or OUTPUT>=VALUE, optionally @SCENARIO");
}

}  // namespace wheelset::cli
