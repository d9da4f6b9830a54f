// wheelset-optimise: the Ipopt commands of `wheelset` (optimise, pareto, and `job start` of
// either), run by `wheelset optimise|pareto ...` with the same arguments (design_forward.cpp).
// A program of its own so that no executable links both Ipopt (CPL/EPL, GPL-incompatible) and
// Ceres's GPL-2+ parts of SuiteSparse (README Licence): this one links Ipopt, never Ceres.
// Options, output, progress and exit codes are those of `wheelset`'s commands (main.cpp);
// `wheelset optimise --help` prints their help.
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "command_runner.hpp"
#include "commands.hpp"
#include "job_start.hpp"
#include "library_versions.hpp"
#include "wheelset/case/version.hpp"
#include "wheelset/numerics/allocator_tuning.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/library_versions.hpp"

namespace {

const char* kUsage =
    "usage: wheelset-optimise optimise|pareto [options]\n"
    "       wheelset-optimise job start optimise|pareto [options]\n"
    "The Ipopt commands of wheelset, run by `wheelset optimise` and `wheelset pareto` (a program of\n"
    "their own: no executable links both Ipopt and Ceres). Their options: `wheelset optimise --help`,\n"
    "`wheelset pareto --help`.\n"
    "wheelset-optimise --version: the version, git revision, model version and libraries of this program\n";

const std::map<std::string, wheelset::cli::CommandFunction> kCommands = {
    {"optimise", wheelset::cli::runOptimise}, {"pareto", wheelset::cli::runPareto}};

// `job start optimise|pareto ...` (only start: every other job verb is `wheelset job`'s).
int runJobStart(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] != "start")
    throw wheelset::ValidationError("job", argv.empty() ? "(missing)" : "'" + argv[0] + "'",
                                    "wheelset-optimise runs only `job start optimise|pareto`");
  return wheelset::cli::startJob(kCommands, argv);
}

}  // namespace

int main(int argc, char** argv) {
  wheelset::tuneAllocatorForLargeResults();  // large results reuse their pages (allocator_tuning.hpp)
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.size() == 1 && all[0] == "--version") {
    std::cout << wheelset::versionText("wheelset-optimise", {wheelset::proto::protobufLibrary(), wheelset::proto::grpcLibrary(),
                                                             wheelset::optimiser::ipoptLibrary()});
    return 0;
  }
  if (all.empty() || all[0] == "--help" || all[0] == "help") {
    std::cout << kUsage;
    return all.empty() ? 2 : 0;
  }
  for (const auto& x : all)
    if (x == "--help" || x == "-h") {  // `wheelset` prints the commands' help (command_help.cpp)
      std::cout << kUsage;
      return 0;
    }
  const std::vector<std::string> args(all.begin() + 1, all.end());
  if (all[0] == "job") return wheelset::cli::runCommand(runJobStart, args);
  const auto it = kCommands.find(all[0]);
  if (it == kCommands.end()) {
    std::cerr << "error: unknown command '" << all[0] << "'\n" << kUsage;
    return 2;
  }
  return wheelset::cli::runCommand(it->second, args);
}
