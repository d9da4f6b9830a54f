#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "vertical_common.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

int runTrack(const std::vector<std::string>& argv) {
  const Args a(argv, {"params", "pads", "damping", "fmin", "fmax", "points", "out-dir"}, {"json"});
  const ParameterTable t = loadTable(a);
  const TrackDamping damping = parseTrackDamping(a.text("damping", "hysteretic"), "--damping");
  const int points = a.integer("points", 2000);
  require(points >= 2 && points <= 1000000, "--points", points, "2 <= --points <= 1000000");
  const FrequencyGrid grid = FrequencyGrid::linear(a.number("fmin", 1.0), a.number("fmax", 700.0), points);
  nlohmann::json j = {{"parameter_file", t.origin()}, {"damping", std::string(toString(damping))}};
  for (PadPreset pads : padPresets(a)) {
    const TrackParameters tp = TrackParameters::fromTable(t, pads, damping);
    const auto alpha = railReceptance(tp, grid);
    const std::string path = outputPath(a, "rail_receptance", pads);
    std::ofstream f(path);
    if (!f) throw ValidationError("--out-dir", "'" + path + "'", "output file is writable");
    f << "# rail point receptance, " << toString(pads) << " pads, " << toString(damping) << " damping\n"
      << "frequency_hz,amplitude_m_per_N,phase_rad\n";
    f.precision(10);
    for (std::size_t i = 0; i < grid.size(); ++i) f << grid[i] << ',' << std::abs(alpha[i]) << ',' << std::arg(alpha[i]) << '\n';
    const TrackFrequencies c = characteristicFrequencies(tp);
    j["presets"][std::string(toString(pads))] = {
        {"csv", path},
        {"static_receptance_m_per_N", std::abs(railReceptance(tp, 0.0))},
        {"rail_on_pad_hz", c.rail_on_pad_hz},
        {"sleeper_on_ballast_hz", c.sleeper_on_ballast_hz},
        {"sleeper_antiresonance_hz", c.sleeper_antiresonance_hz},
        {"lower_cut_on_hz", c.lower_cut_on_hz},
        {"upper_cut_on_hz", c.upper_cut_on_hz}};
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  for (const auto& [name, p] : j["presets"].items())
    std::printf("%s pads (%s damping): static %.3g m/N; rail on pad %.1f Hz, sleeper on ballast %.1f Hz, "
                "anti-resonance %.1f Hz, cut-on %.1f / %.1f Hz -> %s\n",
                name.c_str(), j["damping"].get<std::string>().c_str(), p["static_receptance_m_per_N"].get<double>(),
                p["rail_on_pad_hz"].get<double>(), p["sleeper_on_ballast_hz"].get<double>(),
                p["sleeper_antiresonance_hz"].get<double>(), p["lower_cut_on_hz"].get<double>(),
                p["upper_cut_on_hz"].get<double>(), p["csv"].get<std::string>().c_str());
  return 0;
}

}  // namespace wheelset::cli
