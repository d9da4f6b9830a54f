#pragma once
// Characteristic frequencies of the coupled vertical wheelset–bogie–track system, located on
// its FRFs (for comparison with the published ones, MODEL.md §6).

#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset {

/// Characteristic frequencies of the coupled vertical system (Hz), located on its FRFs.
struct VerticalCharacteristics {
  double bogie_bounce_hz = 0;        // peak of the bogie displacement, equal roughness, 1–10 Hz
  double bogie_roll_hz = 0;          // the same for opposite roughness on the two rails
  double wheelset_on_track_hz = 0;   // peak of the contact force, equal roughness, 15–100 Hz
  double rail_antiresonance_hz = 0;  // local minimum of |alpha_r| between its two cut-on peaks
  double rail_antiresonance_closed_form_hz = 0;  // sqrt((s_p + s_b)/m_s)/2pi, damping ignored
};
VerticalCharacteristics characteristics(const VerticalInteraction& model);

}  // namespace wheelset
