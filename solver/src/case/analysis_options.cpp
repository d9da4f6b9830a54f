#include "wheelset/case/analysis_options.hpp"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

bool AnalysisOptions::flag(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return false;
  if (it->second.empty() || it->second == "true") return true;
  if (it->second == "false") return false;
  throw ValidationError(field(name), "'" + it->second + "'", field(name) + " is true or false");
}

std::string AnalysisOptions::text(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double AnalysisOptions::number(const std::string& name, double fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const char* s = it->second.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (it->second.empty() || end != s + it->second.size())
    throw ValidationError(field(name), "'" + it->second + "'", field(name) + " is a number");
  requireFinite(field(name), v);
  return v;
}

int AnalysisOptions::integer(const std::string& name, int fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const char* s = it->second.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (it->second.empty() || end != s + it->second.size() || errno == ERANGE || v < INT_MIN || v > INT_MAX)
    throw ValidationError(field(name), "'" + it->second + "'", field(name) + " is an integer");
  return static_cast<int>(v);
}

void AnalysisOptions::requireKnown(const std::set<std::string>& known) const {
  for (const auto& [name, value] : values_)
    if (!known.count(name)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ValidationError(field(name), "'" + value + "'", "a known option of this analysis (" + list + ")");
    }
}

}  // namespace wheelset
