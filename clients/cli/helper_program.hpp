#pragma once
// Where `wheelset` finds its helper programs (wheelset-optimise): next to its own executable (the
// build tree), else in <own dir>/<bindir -> libexecdir>/wheelset (an installed tree, wherever its
// prefix: the relative path is fixed at configure time, WHEELSET_BIN_TO_LIBEXEC).

#include <string>
#include <vector>

namespace wheelset::cli {

/// The helper's path; throws std::runtime_error naming the places looked in when it is in neither.
std::string helperProgram(const std::string& name);

/// Replaces this process by helper `name` run with `args` (argv[1..]): its output, progress and
/// exit code are the command's. Returns only on failure (throws std::runtime_error).
[[noreturn]] void execHelper(const std::string& name, const std::vector<std::string>& args);

}  // namespace wheelset::cli
