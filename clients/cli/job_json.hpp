#pragma once
// A server job as users read it (`wheelset job ...` and `wheelset-optimise job start ...`):
// words for its kind and state, times in UTC, durations in seconds.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::cli {

/// Seconds between two instants in milliseconds (to now while the second is 0); -1 before the first.
double jobSeconds(std::int64_t from_ms, std::int64_t to_ms);
/// When it was created, how long it waited and ran (or has been waiting or running so far).
std::string jobTimes(const v1::Job& j);
/// The job without its request and result (null times and durations when not yet).
nlohmann::json jobJson(const v1::Job& j);

}  // namespace wheelset::cli
