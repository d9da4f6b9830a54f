// `wheelset optimise|pareto` (and `job start optimise|pareto`): the Ipopt commands run in the
// helper wheelset-optimise with the same arguments, so that no executable links both Ipopt
// (CPL/EPL) and Ceres's GPL parts of SuiteSparse (README Licence). wheelset-optimise prints, shows
// progress and exits exactly as these commands did in-process.
#include "commands.hpp"
#include "helper_program.hpp"
#include "remote_client.hpp"

namespace wheelset::cli {

namespace {

constexpr const char* kHelper = "wheelset-optimise";

[[noreturn]] void forward(const std::string& command, const std::vector<std::string>& args) {
  std::vector<std::string> argv;
  if (detachJobs()) argv = {"job", "start"};  // `wheelset job start optimise ...`
  argv.push_back(command);
  argv.insert(argv.end(), args.begin(), args.end());
  execHelper(kHelper, argv);
}

}  // namespace

int runOptimise(const std::vector<std::string>& args) { forward("optimise", args); }

int runPareto(const std::vector<std::string>& args) { forward("pareto", args); }

}  // namespace wheelset::cli
