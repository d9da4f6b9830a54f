#pragma once
// Options shared by the drive subcommands (creep, stationary, stability, free-motion, hopf,
// forced).

#include <set>
#include <string>

#include "common.hpp"
#include "wheelset/adhesion_limit_case.hpp"
#include "wheelset/drive_free_motion.hpp"

namespace wheelset::cli {

/// --params --wear --crown-position --condition --mu-s --speed --coupling-damping
/// --guidance-damping --guidance-stiffness --creepage-ratio --motor kloss|circuit
/// --stator-resistance-ratio --out-dir
std::set<std::string> driveOptionNames();
/// --undamped (all structural damping zero) and --json.
std::set<std::string> driveFlagNames();

RailCondition railCondition(const Args& a);
/// The drive model: reference set with the options applied. With --creepage-ratio K the
/// speed is the one at which the motor balances K times the adhesion-limit creepage
/// (K = 1: at the adhesion limit); otherwise --speed (default V_n).
DriveModel driveModel(const Args& a, const ParameterTable& t);
/// The balanced regime nearest the creepage asked for (K s_adh), or the ascending one.
StationaryRegime chosenRegime(const Args& a, const DriveModel& m);

nlohmann::json regimeJson(const StationaryRegime& r);
nlohmann::json stabilityJson(const StabilityResult& s);

}  // namespace wheelset::cli
