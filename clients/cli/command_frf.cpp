#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>

#include "commands.hpp"
#include "vertical_common.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/vertical/vertical_characteristics.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

// Excitations reported: equal roughness on both rails and opposite roughness.
constexpr const char* kExcitations[] = {"equal", "opposite"};

void writeFrfCsv(const std::string& path, const VerticalInteraction& m, const FrequencyGrid& grid) {
  std::ofstream f(path);
  if (!f) throw ValidationError("--out-dir", "'" + path + "'", "output file is writable");
  f << "# " << m.description() << "\n# per unit roughness amplitude (1 m) on both rails, equal or opposite\n";
  f << "frequency_hz";
  for (VerticalOutput o : kVerticalOutputs)
    for (const char* ex : kExcitations)
      for (int w = 1; w <= 2; ++w)
        f << ',' << toString(o) << '_' << ex << "_wheel" << w << "_amplitude_" << unitOf(o) << "_per_m,"
          << toString(o) << '_' << ex << "_wheel" << w << "_phase_rad";
  f << '\n';
  f.precision(10);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const VerticalFrfPoint p = m.frf(2 * std::numbers::pi * grid[i]);
    f << grid[i];
    for (VerticalOutput o : kVerticalOutputs)
      for (double sign : {1.0, -1.0})
        for (int w = 0; w < 2; ++w) {
          const Complex h = p[o](w, 0) + sign * p[o](w, 1);
          f << ',' << std::abs(h) << ',' << std::arg(h);
        }
    f << '\n';
  }
}

}  // namespace

int runFrf(const std::vector<std::string>& argv) {
  auto options = verticalOptionNames();
  options.insert({"fmin", "fmax", "points"});
  const Args a(argv, options, {"json", "undamped"});
  const ParameterTable t = loadTable(a);
  const int points = a.integer("points", 4000);
  require(points >= 2 && points <= 1000000, "--points", points, "2 <= --points <= 1000000");
  const FrequencyGrid grid = FrequencyGrid::linear(a.number("fmin", 0.5), a.number("fmax", 700.0), points);
  nlohmann::json j = {{"wheelset", describeWheelset(loadWheelset(a, t), t)}};
  for (PadPreset pads : padPresets(a)) {
    const VerticalInteraction m = verticalModel(a, t, pads);
    const std::string path = outputPath(a, "vertical_frf", pads);
    writeFrfCsv(path, m, grid);
    const VerticalCharacteristics c = characteristics(m);
    const bool rigid = pads == PadPreset::kRigid;
    const double pub_track = rigid ? published::kRigidOnTrackRigidPadsHz : published::kRigidOnTrackElasticPadsHz;
    const double pub_anti = rigid ? published::kRailAntiResonanceRigidPadsHz : published::kRailAntiResonanceElasticPadsHz;
    j["presets"][std::string(toString(pads))] = {
        {"csv", path},
        {"model", m.description()},
        {"contact_stiffness_n_m", m.contact().stiffness_n_m},
        {"bogie_bounce_hz", c.bogie_bounce_hz},
        {"bogie_roll_hz", c.bogie_roll_hz},
        {"wheelset_on_track_hz", c.wheelset_on_track_hz},
        {"wheelset_on_track_published_hz", pub_track},
        {"rail_antiresonance_hz", c.rail_antiresonance_hz},
        {"rail_antiresonance_closed_form_hz", c.rail_antiresonance_closed_form_hz},
        {"rail_antiresonance_published_hz", pub_anti}};
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  for (const auto& [name, p] : j["presets"].items())
    std::printf("%s pads: bogie bounce %.2f Hz, roll %.2f Hz; wheelset on track %.1f Hz (published ~%.0f); "
                "rail anti-resonance %.1f Hz (closed form %.1f, published ~%.0f) -> %s\n",
                name.c_str(), p["bogie_bounce_hz"].get<double>(), p["bogie_roll_hz"].get<double>(),
                p["wheelset_on_track_hz"].get<double>(), p["wheelset_on_track_published_hz"].get<double>(),
                p["rail_antiresonance_hz"].get<double>(), p["rail_antiresonance_closed_form_hz"].get<double>(),
                p["rail_antiresonance_published_hz"].get<double>(), p["csv"].get<std::string>().c_str());
  return 0;
}

}  // namespace wheelset::cli
