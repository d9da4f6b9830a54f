#pragma once
// Minimal command-line option parsing: "--name value" options and "--flag" switches.
// Unknown options, missing values and unparsable numbers throw ValidationError naming the option.

#include <map>
#include <set>
#include <string>
#include <vector>

namespace wheelset::cli {

class Args {
 public:
  /// `options` take a value, `flags` do not. argv[0] and the subcommand are not passed in.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& options,
       const std::set<std::string>& flags);

  bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string text(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;  // finite
  int integer(const std::string& name, int fallback) const;

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace wheelset::cli
