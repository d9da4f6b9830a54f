#pragma once
// A key/value parameter file with units and provenance (solver/data/lema_reference.csv).
// Format: '#' comment lines, a header "key,value,unit,source,meaning", then one row per
// parameter. Values are SI; the unit column is checked against the unit the reader expects,
// so a file written in other units is rejected rather than silently misread.

#include <map>
#include <mutex>
#include <set>
#include <string>
#include <string_view>

namespace wheelset {

struct ParameterEntry {
  double value = 0.0;   // SI
  std::string unit;     // e.g. "m", "kg*m^2", "1" for dimensionless
  std::string source;   // fit / derived / estimate / public / thesis
  std::string meaning;  // one-line description
  int line = 0;         // line number in the file, for error messages
};

class ParameterTable {
 public:
  ParameterTable() = default;
  ParameterTable(const ParameterTable& o);
  ParameterTable& operator=(const ParameterTable& o);
  /// Parses CSV text; `origin` names the file in error messages. Throws ValidationError
  /// naming origin:line, the key and the rule (bad header, duplicate key, unparsable or
  /// non-finite value, unknown source).
  static ParameterTable parse(std::string_view text, std::string origin);
  static ParameterTable load(const std::string& path);
  /// The reference set embedded in the binaries at build time.
  static const ParameterTable& reference();

  /// Value of `key`, which must exist with unit `unit`. `allow_inf` admits +inf (e.g. a
  /// flat transverse radius); NaN never passes. Marks the key as used.
  double get(const std::string& key, std::string_view unit, bool allow_inf = false) const;
  /// A dimensionless count (unit "1"): a whole number in [lo, hi], ValidationError naming the key
  /// otherwise (e.g. pole pairs, driven wheelsets).
  int getCount(const std::string& key, int lo, int hi) const;
  bool contains(const std::string& key) const { return entries_.count(key) != 0; }
  const ParameterEntry& entry(const std::string& key) const;
  const std::map<std::string, ParameterEntry>& entries() const { return entries_; }
  const std::string& origin() const { return origin_; }

  /// Returns a copy with `key` set to `value` (SI, unit unchanged); the key must exist.
  ParameterTable with(const std::string& key, double value) const;
  /// Returns a copy with `key`, which must be absent, added as `e`; it sorts after the file's rows
  /// (e.line is set to one past the last). For optional keys (track_damping_keys.hpp).
  ParameterTable withAdded(const std::string& key, ParameterEntry e) const;

  /// Keys never read through get(): a misspelt key in a user file shows up here.
  std::set<std::string> unusedKeys() const;

 private:
  std::string origin_;
  std::map<std::string, ParameterEntry> entries_;
  mutable std::mutex used_mutex_;  // get() may be called from several threads
  mutable std::set<std::string> used_;
};

}  // namespace wheelset
