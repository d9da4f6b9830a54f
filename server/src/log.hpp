#pragma once
// Structured logging: one JSON object per line on stderr (one per RPC, one per job transition).

#include <nlohmann/json.hpp>

namespace wheelset::server {

/// Writes `record` (with "ts_unix_ms" added) as one line to stderr; thread-safe. Disabled in tests
/// with setLogEnabled(false).
void logLine(nlohmann::json record);
void setLogEnabled(bool enabled);

}  // namespace wheelset::server
