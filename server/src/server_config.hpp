#pragma once
// wheelset-server's configuration file (--config FILE): every flag of the server also from a file
// (the installed /etc/wheelset/server.conf), read into the same argument list as the command line
// so that one parser (main.cpp) checks both.
//
// The file's lines: `name = value` or a bare `name` (a flag without a value); `#` starts a
// comment (a value cannot contain '#'); blank lines are ignored; `name` is a long option without
// its "--"; a name at most once; no `config` inside a file. The command line overrides the file:
// its arguments come after the file's, and the parser keeps the last value of a flag.

#include <stdexcept>
#include <string>
#include <vector>

namespace wheelset::server {

/// One argument as the parser reads it, with where it came from: "FILE:LINE" for a line of a
/// config file, "" for the command line (an error names it).
struct Argument {
  std::string text;
  std::string origin;
};

/// A long option of the server: its name without "--", and whether a value follows it.
struct OptionSpec {
  std::string name;
  bool takes_value = true;
};

/// A config file that cannot be read or has a bad line; what() names FILE:LINE, the name and the
/// rule broken.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The lines of a config file (`text`, read from `file`) as arguments: "--name" and, for an
/// option that takes one, its value. Throws ConfigError for a name not in `options`, a missing
/// value, a value given to a bare flag, a name given twice or a nested `config`.
std::vector<Argument> parseConfigText(const std::string& text, const std::string& file,
                                      const std::vector<OptionSpec>& options);

/// The command line (argv without the program) with `--config FILE` (at most once, anywhere)
/// replaced: the file's arguments first, then the rest of the command line, which thereby
/// overrides the file. Throws ConfigError for an unreadable or bad file, or a second --config.
std::vector<Argument> expandConfig(const std::vector<std::string>& command_line,
                                   const std::vector<OptionSpec>& options);

}  // namespace wheelset::server
