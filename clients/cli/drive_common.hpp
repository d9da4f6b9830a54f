#pragma once
// Options shared by the drive subcommands (creep, stationary, stability, free-motion, hopf,
// forced).

#include <set>
#include <string>

#include "case_options.hpp"
#include "common.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/case/result_json.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/drive/drive_free_motion.hpp"

namespace wheelset::cli {

/// The drive options (case_options.hpp) and --undamped, --json.
std::set<std::string> driveOptionNames();
std::set<std::string> driveFlagNames();

}  // namespace wheelset::cli
