#include "wheelset/case/analysis_options.hpp"

#include <climits>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

bool AnalysisOptions::flag(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return false;
  if (it->second.empty() || it->second == "true") return true;
  if (it->second == "false") return false;
  throw ValidationError(field(name), "'" + it->second + "'", field(name) + " is true or false");
}

bool AnalysisOptions::onOff(const std::string& name, bool fallback) const {
  const std::string v = text(name, fallback ? "on" : "off");
  if (v == "on") return true;
  if (v == "off") return false;
  throw ValidationError(field(name), "'" + v + "'", field(name) + " is on or off");
}

std::string AnalysisOptions::text(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double AnalysisOptions::number(const std::string& name, double fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : parseNumber(it->second, field(name));
}

int AnalysisOptions::integer(const std::string& name, int fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : static_cast<int>(parseInteger(it->second, field(name), INT_MIN, INT_MAX));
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
