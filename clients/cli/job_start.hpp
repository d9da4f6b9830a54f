#pragma once
// `job start KIND [options]`: KIND's own command run with --server, stopped once its job is
// accepted; prints the job's id (or, with --json, the job). Shared by `wheelset job start` and
// `wheelset-optimise job start optimise|pareto` (the Ipopt commands run there).

#include <map>
#include <string>
#include <vector>

namespace wheelset::cli {

using CommandFunction = int (*)(const std::vector<std::string>&);

/// argv: "start", KIND, KIND's options. `kinds`: the commands that can start a job, by name.
int startJob(const std::map<std::string, CommandFunction>& kinds, const std::vector<std::string>& argv);

}  // namespace wheelset::cli
