#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

void printModes(const nlohmann::json& j) {
  const auto& w = j["wheelset"];
  std::printf("Wheelset: %s, wear %s (R = %.3f m, J_xr = %.1f kg m^2), crown at b = %.3f m\n",
              w["parameter_file"].get<std::string>().c_str(), w["wear"].get<std::string>().c_str(),
              w["wheel_radius_m"].get<double>(), w["wheel_axial_inertia_kgm2"].get<double>(),
              w["crown_position_m"].get<double>());
  for (const char* model : {"torsion", "bending"}) {
    std::printf("%s natural frequencies (exact)%s:\n", model,
                std::string(model) == "bending" && j["bending"]["axle_boxes"].get<bool>() ? ", with axle boxes" : "");
    for (const auto& m : j[model]["modes"]) {
      std::printf("  mode %d  %-7s %9.3f Hz", m["index"].get<int>(), m["kind"].get<std::string>().c_str(),
                  m["frequency_hz"].get<double>());
      if (m.contains("symmetry_index")) std::printf("  symmetry %+.2f", m["symmetry_index"].get<double>());
      if (m.contains("published_hz"))
        std::printf("  thesis %.1f Hz (%+.2f %%)", m["published_hz"].get<double>(), m["deviation_percent"].get<double>());
      std::printf("\n");
    }
  }
  std::printf("deviations from the thesis: README, \"Torsion and bending (MODEL.md §1-2)\" (torsion fitted, bending not "
              "calibrated in the reference set) and \"Calibrated set\" (stage 1a, bending)\n");
}

}  // namespace

AnalysisCommand modesCommand() {
  return {AnalysisKind::kModes, OperatingPointKind::kSpeed, false, false, false, {"axle-boxes"}, printModes};
}

int runModes(const std::vector<std::string>& argv) { return runAnalysisCommand(modesCommand(), argv); }

}  // namespace wheelset::cli
