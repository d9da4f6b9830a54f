#pragma once
// Options shared by the vertical-dynamics subcommands (track, frf, spectra, forces).

#include <string>
#include <vector>

#include "common.hpp"
#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset::cli {

/// Options every vertical subcommand accepts, in addition to the wheelset ones.
std::set<std::string> verticalOptionNames();

/// --pads elastic|rigid|both (default both).
std::vector<PadPreset> padPresets(const Args& a);
/// The coupled model for one pad preset: --damping hysteretic|viscous, --undamped, --modes N.
VerticalInteraction verticalModel(const Args& a, const ParameterTable& t, PadPreset pads);

/// Roughness lines and phases: --speed M/S (default V_n = 71.4 km/h), --roughness FILE and
/// --roughness-column NAME (default the embedded table, CNOSSOS_M_dB; ERRI B176 beyond 2 m),
/// --df HZ, --fmax HZ, --seed N, --equal-phases.
struct Excitation {
  RoughnessLines lines;
  RailPhases phases;
  PhaseOptions phase_options;
};
Excitation excitation(const Args& a);
nlohmann::json excitationJson(const Excitation& e);

/// Output file for a pad preset: --out-dir DIR (default .) / <stem>_<pads>.csv.
/// A warning on stderr when a wheel loses contact (fractions of the time, 0..1).
void warnContactLoss(const std::string& what, double fraction1, double fraction2);
std::string outputPath(const Args& a, const std::string& stem, PadPreset pads);

}  // namespace wheelset::cli
