#pragma once
// One command run with the exit codes scripts rely on (main.cpp's header comment): shared by
// `wheelset` and `wheelset-optimise`, so that a command behaves the same in either program.

#include <string>
#include <vector>

#include "job_start.hpp"

namespace wheelset::cli {

/// Runs `command` on `args`; an error is printed on stderr and becomes its exit code
/// (2 invalid input or over budget, 3/4 server job failed / server unavailable, 1 otherwise).
int runCommand(CommandFunction command, const std::vector<std::string>& args);

}  // namespace wheelset::cli
