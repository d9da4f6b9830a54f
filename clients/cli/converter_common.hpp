#pragma once
// What the converter-drive commands (campbell, start-up) share: they sweep or run through speeds
// of their own, so the options that fix one operating point are refused rather than ignored.

#include <string>
#include <vector>

namespace wheelset::cli {

/// ValidationError naming the first of --speed, --creepage-ratio, --operating-point in `argv`:
/// `command` takes its speeds from `own` (e.g. "--speeds V1:V2:N"). A --case file's operating
/// point is kept and does not matter.
void refuseOperatingPointOptions(const std::vector<std::string>& argv, const std::string& command,
                                 const std::string& own);

/// The same for any options in `options` (e.g. --duration): `rule` says why.
void refuseOptions(const std::vector<std::string>& argv, const std::vector<std::string>& options,
                   const std::string& rule);

}  // namespace wheelset::cli
