// The evaluation cache of the job store (job_store.hpp): values by (model version, case JSON,
// outputs), bounded to StoreOptions::cache_entries by evicting the least recently used. Every
// write here is best effort: a failure (a full disk) is logged, and the caller carries on as
// though there were no cache.
#include <sqlite3.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "job_store.hpp"
#include "sqlite_statement.hpp"

namespace wheelset::server {

using sqlite::Stmt;

std::string JobStore::cacheKey(const std::string& model_version, const std::string& case_json, const std::string& outputs) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  auto mix = [&](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator (never a byte of UTF-8 text)
    h *= 1099511628211ull;
  };
  mix(model_version);
  mix(case_json);
  mix(outputs);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Strictly increasing and close to the clock: entries used within one millisecond still keep
// their order (the eviction takes the smallest first).
std::int64_t JobStore::nextUseLocked() {
  use_clock_ = std::max(use_clock_ + 1, nowUnixMs());
  return use_clock_;
}

std::optional<std::map<std::string, double>> JobStore::cachedValues(const std::string& model_version,
                                                                     const std::string& case_json,
                                                                     const std::string& outputs) {
  std::lock_guard lock(mutex_);
  const std::string key = cacheKey(model_version, case_json, outputs);
  std::string text;
  {
    Stmt q(db_, "SELECT model_version, case_json, outputs, output_values FROM evaluations WHERE cache_key = ?");
    q.bind(1, key);
    if (!q.step()) return std::nullopt;
    if (q.text(0) != model_version || q.text(1) != case_json || q.text(2) != outputs) return std::nullopt;  // collision
    text = q.text(3);
  }
  std::map<std::string, double> values;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) return std::nullopt;
    values[line.substr(0, eq)] = std::strtod(line.c_str() + eq + 1, nullptr);
  }
  try {
    Stmt(db_, "UPDATE evaluations SET last_used_unix_ms = ? WHERE cache_key = ?").bind(1, nextUseLocked()).bind(2, key).step();
  } catch (const std::exception& e) {
    noteDroppedWrite("evaluation cache use mark", e);  // the hit stands; the entry may be evicted sooner
  }
  return values;
}

void JobStore::storeValues(const std::string& model_version, const std::string& case_json, const std::string& outputs,
                           const std::map<std::string, double>& values) {
  std::string text;
  char buf[64];
  for (const auto& [k, v] : values) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    text += k + "=" + buf + "\n";
  }
  const std::string key = cacheKey(model_version, case_json, outputs);
  std::lock_guard lock(mutex_);
  try {
    bool existed = false;
    {
      Stmt q(db_, "SELECT 1 FROM evaluations WHERE cache_key = ?");
      q.bind(1, key);
      existed = q.step();
    }
    const std::int64_t now = nowUnixMs();
    Stmt(db_,
         "INSERT OR REPLACE INTO evaluations(cache_key, model_version, case_json, outputs, output_values, "
         "created_unix_ms, last_used_unix_ms) VALUES(?, ?, ?, ?, ?, ?, ?)")
        .bind(1, key).bind(2, model_version).bind(3, case_json).bind(4, outputs).bind(5, text).bind(6, now)
        .bind(7, nextUseLocked()).step();
    if (!existed) ++cache_count_;
    if (cache_count_ > options_.cache_entries) evictCacheLocked();
  } catch (const std::exception& e) {
    noteDroppedWrite("evaluation cache write", e);
  }
}

void JobStore::evictCacheLocked() {
  const std::int64_t excess = cache_count_ - options_.cache_entries;
  if (excess <= 0) return;
  Stmt(db_, "DELETE FROM evaluations WHERE rowid IN (SELECT rowid FROM evaluations ORDER BY last_used_unix_ms LIMIT ?)")
      .bind(1, excess).step();
  cache_count_ -= sqlite3_changes(db_);
}

std::int64_t JobStore::cacheEntries() {
  std::lock_guard lock(mutex_);
  return cache_count_;
}

}  // namespace wheelset::server
