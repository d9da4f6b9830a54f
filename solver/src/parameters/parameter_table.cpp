#include "wheelset/parameters/parameter_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "wheelset/numerics/csv_text.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

extern const char* const kEmbeddedReferenceCsv;  // generated at build time from the data file

namespace {

std::vector<std::string> splitCsvRow(const std::string& line) {
  // The meaning column may contain commas: split into at most 5 fields.
  std::vector<std::string> out;
  std::size_t start = 0;
  while (out.size() < 4) {
    const auto comma = line.find(',', start);
    if (comma == std::string::npos) break;
    out.push_back(trimCsvCell(std::string_view(line).substr(start, comma - start)));
    start = comma + 1;
  }
  out.push_back(trimCsvCell(std::string_view(line).substr(start)));
  return out;
}

bool parseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

ParameterTable ParameterTable::parse(std::string_view text, std::string origin) {
  ParameterTable t;
  t.origin_ = std::move(origin);
  std::istringstream in{std::string(text)};
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  static const std::set<std::string> kSources = {"fit", "derived", "estimate", "public",
                                                 "thesis", "user", "identified"};
  while (std::getline(in, line)) {
    ++line_no;
    const std::string trimmed = trimCsvCell(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::string where = t.origin_ + ":" + std::to_string(line_no);
    const auto fields = splitCsvRow(trimmed);
    if (!header_seen) {
      if (fields.size() != 5 || fields[0] != "key" || fields[1] != "value" ||
          fields[2] != "unit" || fields[3] != "source" || fields[4] != "meaning") {
        throw ValidationError(where + " header", trimmed,
                              "header is 'key,value,unit,source,meaning'");
      }
      header_seen = true;
      continue;
    }
    if (fields.size() != 5) {
      throw ValidationError(where, trimmed, "a row has 5 fields: key,value,unit,source,meaning");
    }
    const std::string& key = fields[0];
    if (key.empty()) throw ValidationError(where + " key", "''", "key is not empty");
    if (t.entries_.count(key)) {
      throw ValidationError(where + " " + key, fields[1],
                            "each key appears once (first at line " +
                                std::to_string(t.entries_.at(key).line) + ")");
    }
    ParameterEntry e;
    if (!parseDouble(fields[1], &e.value) || std::isnan(e.value)) {
      throw ValidationError(where + " " + key, "'" + fields[1] + "'", "value is a number");
    }
    if (!kSources.count(fields[3])) {
      throw ValidationError(where + " " + key + ".source", "'" + fields[3] + "'",
                            "source is one of fit, derived, estimate, public, thesis, user, "
                            "identified");
    }
    if (fields[2].empty()) throw ValidationError(where + " " + key + ".unit", "''", "unit is given");
    e.unit = fields[2];
    e.source = fields[3];
    e.meaning = fields[4];
    e.line = line_no;
    t.entries_.emplace(key, std::move(e));
  }
  if (!header_seen) {
    throw ValidationError(t.origin_, "(no header)", "file has the header 'key,value,unit,source,meaning'");
  }
  return t;
}

ParameterTable ParameterTable::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ValidationError("parameter file", "'" + path + "'", "file exists and is readable");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse(ss.str(), path);
}

const ParameterTable& ParameterTable::reference() {
  static const ParameterTable table =
      parse(kEmbeddedReferenceCsv, "solver/data/lema_reference.csv (embedded)");
  return table;
}

const ParameterEntry& ParameterTable::entry(const std::string& key) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    throw ValidationError(origin_ + " " + key, "(missing)", "key is present in the parameter file");
  }
  return it->second;
}

int ParameterTable::getCount(const std::string& key, int lo, int hi) const {
  const double v = get(key, "1");
  require(v == std::round(v), key, v, key + " is a whole number");
  require(v >= lo && v <= hi, key, v, std::to_string(lo) + " <= " + key + " <= " + std::to_string(hi));
  return static_cast<int>(v);
}

double ParameterTable::get(const std::string& key, std::string_view unit, bool allow_inf) const {
  const ParameterEntry& e = entry(key);
  const std::string where = origin_ + ":" + std::to_string(e.line) + " " + key;
  if (e.unit != unit) {
    throw ValidationError(where + ".unit", "'" + e.unit + "'", "unit is '" + std::string(unit) + "'");
  }
  if (std::isnan(e.value) || (std::isinf(e.value) && !(allow_inf && e.value > 0))) {
    throw ValidationError(where, formatValue(e.value), key + " is finite");
  }
  std::lock_guard lock(used_mutex_);
  used_.insert(key);
  return e.value;
}

ParameterTable ParameterTable::with(const std::string& key, double value) const {
  ParameterTable copy = *this;
  const auto it = copy.entries_.find(key);
  if (it == copy.entries_.end()) {
    throw ValidationError(origin_ + " " + key, "(missing)", "key is present in the parameter file");
  }
  it->second.value = value;
  it->second.source = "user";
  return copy;
}

ParameterTable ParameterTable::withAdded(const std::string& key, ParameterEntry e) const {
  if (contains(key)) throw ValidationError(origin_ + " " + key, "(present)", "an added key is not in the parameter file");
  ParameterTable copy = *this;
  int last = 0;
  for (const auto& [k, entry] : entries_) last = std::max(last, entry.line);
  e.line = last + 1;
  copy.entries_.emplace(key, std::move(e));
  return copy;
}

ParameterTable::ParameterTable(const ParameterTable& o)
    : origin_(o.origin_), entries_(o.entries_) {
  std::lock_guard lock(o.used_mutex_);
  used_ = o.used_;
}

ParameterTable& ParameterTable::operator=(const ParameterTable& o) {
  if (this == &o) return *this;
  origin_ = o.origin_;
  entries_ = o.entries_;
  std::scoped_lock lock(used_mutex_, o.used_mutex_);
  used_ = o.used_;
  return *this;
}

std::set<std::string> ParameterTable::unusedKeys() const {
  std::lock_guard lock(used_mutex_);
  std::set<std::string> out;
  for (const auto& [k, e] : entries_)
    if (!used_.count(k)) out.insert(k);
  return out;
}

}  // namespace wheelset
