#include "vertical_common.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "wheelset/parameters/published.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

std::set<std::string> verticalOptionNames() {
  return {"params", "wear", "crown-position", "pads", "damping", "modes", "out-dir"};
}

std::vector<PadPreset> padPresets(const Args& a) {
  const std::string p = a.text("pads", "both");
  if (p == "both") return {PadPreset::kRigid, PadPreset::kElastic};
  if (p != "elastic" && p != "rigid") throw ValidationError("--pads", "'" + p + "'", "--pads is one of elastic, rigid, both");
  return {parsePadPreset(p, "--pads")};
}

VerticalInteraction verticalModel(const Args& a, const ParameterTable& t, PadPreset pads) {
  const WheelsetParameters w = loadWheelset(a, t);
  const TrackDamping damping = parseTrackDamping(a.text("damping", "hysteretic"), "--damping");
  VerticalOptions o;
  o.elastic_modes = a.integer("modes", 2);
  o.damped = !a.flag("undamped");
  return VerticalInteraction(w, SuspensionParameters::fromTable(t), ContactParameters::fromTable(t),
                             TrackParameters::fromTable(t, pads, damping), o);
}

Excitation excitation(const Args& a) {
  RoughnessExcitation ex = RoughnessExcitation::reference();
  const std::string column = a.text("roughness-column", "CNOSSOS_M_dB");
  if (a.has("roughness")) {
    const std::string path = a.text("roughness", "");
    std::ifstream f(path);
    if (!f) throw ValidationError("--roughness", "'" + path + "'", "--roughness is a readable file");
    std::stringstream ss;
    ss << f.rdbuf();
    ex.bands = RoughnessSpectrum::parseCsv(ss.str(), column, path);
  } else {
    ex.bands = RoughnessSpectrum::reference(column);
  }
  const double speed = a.number("speed", published::kNominalSpeedKmh / 3.6);
  const LineGrid grid{a.number("df", 0.2), a.number("fmax", 1000.0)};
  Excitation e;
  e.lines = roughnessLines(ex, speed, grid);
  const int seed = a.integer("seed", 1);
  require(seed >= 0, "--seed", seed, "--seed >= 0");
  e.phase_options = PhaseOptions{static_cast<std::uint64_t>(seed), a.flag("equal-phases")};
  e.phases = drawPhases(e.lines.frequency_hz.size(), e.phase_options);
  return e;
}

nlohmann::json excitationJson(const Excitation& e) {
  return {{"roughness", e.lines.provenance},
          {"speed_m_s", e.lines.speed_m_s},
          {"speed_kmh", e.lines.speed_m_s * 3.6},
          {"df_hz", e.lines.df_hz},
          {"lines", e.lines.frequency_hz.size()},
          {"roughness_rms_m", std::sqrt(e.lines.variance())},
          {"seed", e.phase_options.seed},
          {"equal_phases", e.phase_options.equal_on_both_rails}};
}

void warnContactLoss(const std::string& what, double fraction1, double fraction2) {
  if (fraction1 <= 0 && fraction2 <= 0) return;
  std::fprintf(stderr,
               "warning: %s: wheel-rail contact lost (Q <= 0) %.3g %% / %.3g %% of the time on wheel 1 / 2; the "
               "linear vertical model assumes permanent contact, so these loads are beyond its validity\n",
               what.c_str(), 100 * fraction1, 100 * fraction2);
}

std::string outputPath(const Args& a, const std::string& stem, PadPreset pads) {
  return outputFile(a, stem + "_" + std::string(toString(pads)) + ".csv");
}

}  // namespace wheelset::cli
