// wheelset params: the parameter set a case resolves to (the library's "params" analysis), locally
// or with --server (the server's embedded set with the case's overrides).
#include <iostream>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

void printParameters(const nlohmann::json& j) {
  std::cout << "Parameter set: " << j["parameter_file"].get<std::string>() << "\n";
  for (const auto& [k, e] : j["parameters"].items()) {
    std::cout << "  " << k << " = ";
    if (e["value"].is_number()) std::cout << e["value"].get<double>();
    else std::cout << e["value"].get<std::string>();
    std::cout << ' ' << e["unit"].get<std::string>() << "  [" << e["source"].get<std::string>() << "] "
              << e["meaning"].get<std::string>() << '\n';
  }
}

}  // namespace

AnalysisCommand paramsCommand() {
  return {AnalysisKind::kParameters, OperatingPointKind::kSpeed, false, false, false, {}, printParameters};
}

int runParams(const std::vector<std::string>& argv) { return runAnalysisCommand(paramsCommand(), argv); }

}  // namespace wheelset::cli
