#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

void printReceptance(const nlohmann::json& j) {
  const auto& f = j["receptance"]["frequency_hz"];
  std::printf("%s receptance (%s), %zu points %.1f-%.1f Hz -> %s\n", j["model"].get<std::string>().c_str(),
              j["receptance"]["method"].get<std::string>().c_str(), f.size(), f.front().get<double>(),
              f.back().get<double>(), j["csv"].get<std::string>().c_str());
}

}  // namespace

AnalysisCommand receptanceCommand() {
  return {AnalysisKind::kReceptance, OperatingPointKind::kSpeed, false, false, false, {"axle-boxes"}, printReceptance};
}

int runReceptance(const std::vector<std::string>& argv) { return runAnalysisCommand(receptanceCommand(), argv); }

}  // namespace wheelset::cli
