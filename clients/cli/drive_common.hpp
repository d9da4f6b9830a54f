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

/// A drive command's case and its resolved operating point (default: the set's nominal speed;
/// --creepage-ratio K: the speed where the motor balances K times the adhesion-limit creepage;
/// --operating-point adhesion-limit | nominal-torque as in the forced response).
struct DriveSetup {
  AnalysisCase analysis_case;
  OperatingPointResult point;
};
DriveSetup driveSetup(const Args& a);


}  // namespace wheelset::cli
