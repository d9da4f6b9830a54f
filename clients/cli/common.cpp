#include "common.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "wheelset/parameters/parameter_file.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

ParameterTable loadTable(const Args& a) {
  if (!a.has("params")) return ParameterTable::reference();
  ParameterTable t = ParameterTable::load(a.text("params", ""));
  validateParameterFile(t);  // a misspelt or unknown key is an error, not ignored
  return t;
}

WheelsetParameters loadWheelset(const Args& a, const ParameterTable& t) {
  WheelsetParameters p = WheelsetParameters::fromTable(t);
  p.wear = parseWearState(a.text("wear", "new"), "--wear");
  p.crown_position_m = a.number("crown-position", p.crown_position_m);
  p.validate();
  return p;
}

nlohmann::json describeWheelset(const WheelsetParameters& p, const ParameterTable& t) {
  return {{"parameter_file", t.origin()},
          {"wear", std::string(toString(p.wear))},
          {"wheel_radius_m", p.wheelRadius()},
          {"wheel_axial_inertia_kgm2", p.wheelAxialInertia()},
          {"wheel_mass_kg", p.wheelMass()},
          {"crown_position_m", p.crown_position_m},
          {"axle_length_m", p.axle_length_m},
          {"wheel_positions_m", {p.wheel1Position(), p.wheel2Position()}}};
}

void writeReceptanceCsv(const std::string& path, const ReceptanceTable& t, const std::string& unit) {
  std::ofstream f(path);
  if (!f) throw ValidationError("--out", "'" + path + "'", "--out is a writable file");
  f << "# " << t.method << "\nfrequency_hz";
  for (const auto& n : t.names) f << ',' << n << "_amplitude_" << unit << ',' << n << "_phase_rad";
  f << '\n';
  f.precision(10);
  for (std::size_t i = 0; i < t.frequency_hz.size(); ++i) {
    f << t.frequency_hz[i];
    for (const auto& c : t.columns) f << ',' << std::abs(c[i]) << ',' << std::arg(c[i]);
    f << '\n';
  }
}

nlohmann::json receptanceJson(const ReceptanceTable& t, const std::string& unit) {
  nlohmann::json j = {{"method", t.method}, {"unit", unit}, {"frequency_hz", t.frequency_hz}};
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    std::vector<double> amp, ph;
    for (const auto& v : t.columns[c]) {
      amp.push_back(std::abs(v));
      ph.push_back(std::arg(v));
    }
    j["columns"][t.names[c]] = {{"amplitude", amp}, {"phase_rad", ph}};
  }
  return j;
}

std::string outputFile(const Args& a, const std::string& name) {
  const std::filesystem::path dir = a.text("out-dir", ".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ValidationError("--out-dir", "'" + dir.string() + "'", "--out-dir can be created");
  return (dir / name).string();
}

}  // namespace wheelset::cli
