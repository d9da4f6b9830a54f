#pragma once
// Options and helpers shared by the subcommands of the `wheelset` program.

#include <string>

#include "args.hpp"

namespace wheelset::cli {

/// The path --out-dir DIR / name (default DIR: .), creating DIR.
std::string outputFile(const Args& a, const std::string& name);

}  // namespace wheelset::cli
