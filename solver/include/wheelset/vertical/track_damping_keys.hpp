#pragma once
// Optional parameter-file keys for the track's viscous damping coefficients (issue 8 §3: "viscous
// coefficients become parameter-file keys when given"), all in N*s/m^2 per metre of rail:
//   track.pad_damping_elastic, track.pad_damping_rigid   c_p of each pad preset
//   track.ballast_damping                                 c_b (both presets)
// Absent (the reference set), viscous damping matches c = eta s / omega at the preset's sleeper
// anti-resonance (TrackParameters::fromTable), exactly as before the keys existed. Present, a key
// replaces the matched value for viscous damping; it is read and validated whatever the damping
// model, so a file is checked the same way either way. Optional rather than in the reference set
// so that a fit of the loss factors keeps parametrising the viscous route; a case override or a
// fit may add them to a table that lacks them.

#include <optional>
#include <string>
#include <vector>

#include "wheelset/parameters/parameter_table.hpp"
#include "wheelset/vertical/track.hpp"

namespace wheelset {

inline constexpr const char* kViscousDampingUnit = "N*s/m^2";
inline constexpr const char* kBallastDampingKey = "track.ballast_damping";
/// "track.pad_damping_<preset>".
std::string padDampingKey(PadPreset p);

struct OptionalParameterKey {
  std::string key, unit, meaning;
};
/// The three keys above, with unit and meaning (for a table that adds one).
const std::vector<OptionalParameterKey>& viscousTrackDampingKeys();
/// The entry of `key` in viscousTrackDampingKeys(), or nullptr when it is not one of them.
const OptionalParameterKey* findViscousTrackDampingKey(const std::string& key);

/// The key's value in t (unit N*s/m^2, finite, >= 0; ValidationError naming the key), or nullopt
/// when t lacks it.
std::optional<double> viscousDampingFromTable(const ParameterTable& t, const std::string& key);
/// The coefficient a key stands for in t: its value when present, else the matched one that
/// viscous damping would use (a pad key: of its own preset; the ballast key: of `pads`).
double resolvedViscousDamping(const ParameterTable& t, const std::string& key, PadPreset pads);
/// t with `key` (one of the keys above) set to `value`, added (source "user") when t lacks it.
ParameterTable withViscousDamping(const ParameterTable& t, const std::string& key, double value);

}  // namespace wheelset
