#pragma once
// The options of an analysis beyond its case (grids, sample rates, model choices), as text by
// name, read and checked by the analysis itself so that every front-end gets the same rules.
// Errors name the option as its front-end spells it: the CLI passes prefix "--" (--points), the
// server "options." (options.points).

#include <map>
#include <set>
#include <string>

namespace wheelset {

class AnalysisOptions {
 public:
  AnalysisOptions() = default;
  AnalysisOptions(std::map<std::string, std::string> values, std::string prefix)
      : values_(std::move(values)), prefix_(std::move(prefix)) {}

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  /// A flag is given as "true" / "false" (or "" meaning true).
  bool flag(const std::string& name) const;
  /// A switch given as "on" / "off" (`fallback` when absent).
  bool onOff(const std::string& name, bool fallback) const;
  std::string text(const std::string& name, const std::string& fallback) const;
  double number(const std::string& name, double fallback) const;  // finite
  int integer(const std::string& name, int fallback) const;
  /// "prefix + name", the option as the user typed it.
  std::string field(const std::string& name) const { return prefix_ + name; }
  /// ValidationError for an option that is not in `known`.
  void requireKnown(const std::set<std::string>& known) const;
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
  std::string prefix_ = "options.";
};

}  // namespace wheelset
