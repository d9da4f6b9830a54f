#pragma once
// Minimal command-line option parsing: "--name value" options and "--flag" switches.
// Unknown options, missing values and unparsable numbers throw ValidationError naming the option.
// An option named in `repeatable` may be given several times: values() returns every occurrence
// in order (text/number return the last one); any other option may be given once only.

#include <map>
#include <set>
#include <string>
#include <vector>

namespace wheelset::cli {

class Args {
 public:
  /// `options` take a value, `flags` do not; `repeatable` options (they need not be listed in
  /// `options` too) may be given several times, any other option at most once (a second value
  /// would otherwise be lost).
  /// argv[0] and the subcommand are not passed in.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& options,
       const std::set<std::string>& flags, const std::set<std::string>& repeatable = {});

  bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  std::string text(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;  // finite
  int integer(const std::string& name, int fallback) const;
  /// Every value of a repeatable option, in the order given (empty if absent).
  std::vector<std::string> values(const std::string& name) const;

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_;
  std::set<std::string> flags_;
};

}  // namespace wheelset::cli
