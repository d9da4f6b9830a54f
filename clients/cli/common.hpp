#pragma once
// Options and helpers shared by the subcommands of the `wheelset` program.

#include <string>

#include "args.hpp"
#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset::cli {

/// --params FILE (default: the embedded reference set).
ParameterTable loadTable(const Args& a);
/// The path --out-dir DIR / name (default DIR: .), creating DIR.
std::string outputFile(const Args& a, const std::string& name);

}  // namespace wheelset::cli
