#pragma once
// `wheelset COMMAND --help`: what the command does and its options.

#include <string>

namespace wheelset::cli {

std::string commandHelp(const std::string& command);

}  // namespace wheelset::cli
