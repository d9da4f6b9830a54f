#pragma once
// The pad presets of the vertical and forced-response commands: one case per preset.

#include <vector>

#include "args.hpp"
#include "wheelset/vertical/track.hpp"

namespace wheelset::cli {

/// --pads elastic|rigid|both (default both).
std::vector<PadPreset> padPresets(const Args& a);

}  // namespace wheelset::cli
