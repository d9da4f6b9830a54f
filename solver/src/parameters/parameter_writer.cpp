#include "wheelset/parameters/parameter_writer.hpp"

#include <algorithm>
#include <set>
#include <sstream>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {
// The provenances ParameterTable::parse accepts.
const std::set<std::string> kSources = {"fit", "derived", "estimate", "public", "thesis", "user", "identified"};

void requireCell(const std::string& key, const std::string& column, const std::string& text) {
  // key, value, unit and source are split at commas by the reader; the meaning (last) may hold them.
  const bool ok = text.find_first_of(",\n\r") == std::string::npos;
  if (!ok) throw ValidationError("parameter file " + key + "." + column, "'" + text + "'", column + " has no comma or line break");
}
}  // namespace

std::string formatParameterFile(const ParameterTable& t, const std::vector<std::string>& comments,
                                const std::map<std::string, std::string>& sources) {
  for (const auto& [key, source] : sources) {
    if (!t.contains(key)) throw ValidationError("parameter file " + key, "(missing)", "a key of the parameter set");
    if (!kSources.count(source))
      throw ValidationError("parameter file " + key + ".source", "'" + source + "'",
                            "source is one of fit, derived, estimate, public, thesis, user, identified");
  }
  std::vector<const std::pair<const std::string, ParameterEntry>*> rows;
  for (const auto& kv : t.entries()) rows.push_back(&kv);
  std::stable_sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->second.line < b->second.line; });
  std::ostringstream out;
  for (const std::string& c : comments) {
    std::istringstream lines(c);
    for (std::string l; std::getline(lines, l);) out << "# " << l << '\n';
  }
  out << "key,value,unit,source,meaning\n";
  for (const auto* kv : rows) {
    const std::string& key = kv->first;
    const ParameterEntry& e = kv->second;
    const auto s = sources.find(key);
    const std::string& source = s == sources.end() ? e.source : s->second;
    requireCell(key, "key", key);
    requireCell(key, "unit", e.unit);
    requireCell(key, "source", source);
    if (e.meaning.find_first_of("\n\r") != std::string::npos)
      throw ValidationError("parameter file " + key + ".meaning", "'" + e.meaning + "'", "meaning is one line");
    out << key << ',' << formatValue(e.value) << ',' << e.unit << ',' << source << ',' << e.meaning << '\n';
  }
  return out.str();
}

}  // namespace wheelset
