// `wheelset campbell`: the Campbell diagram of the converter-fed drive along its traction
// characteristic (MODEL.md §5b), and its text print: one line per crossing and the peak.
#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"
#include "converter_common.hpp"

namespace wheelset::cli {

namespace {

void printCampbell(const nlohmann::json& j) {
  const auto& v = j["speeds"];
  const auto& h = j["harmonics"];
  std::printf("%s\n", j["model"].get<std::string>().c_str());
  std::printf("Campbell diagram from %.1f to %.1f km/h (%d speeds), harmonics 6 f1 (%.3g) and 12 f1 (%.3g) of the mean "
              "torque; %d speeds adhesion-limited\n",
              v["min_m_s"].get<double>() * 3.6, v["max_m_s"].get<double>() * 3.6, v["count"].get<int>(),
              h["order6_amplitude"].get<double>(), h["order12_amplitude"].get<double>(),
              j["adhesion_limited_points"].get<int>());
  if (j["crossings"].empty()) std::printf("no crossing of a drive mode with 6 f1 or 12 f1 in this speed range\n");
  for (const auto& x : j["crossings"])
    std::printf("  %2d f1 x %-11s at %7.2f km/h  %7.2f Hz (f1 %6.2f Hz, damping ratio %.4f)  linearised amplitude: "
                "traction %9.4g N, coupling %9.4g N m%s\n",
                x["order"].get<int>(), x["mode"].get<std::string>().c_str(), x["speed_kmh"].get<double>(),
                x["frequency_hz"].get<double>(), x["supply_frequency_hz"].get<double>(), x["damping_ratio"].get<double>(),
                x["traction_amplitude_n"].get<double>(), x["coupling_amplitude_nm"].get<double>(),
                x["adhesion_limited"].get<bool>() ? "  [adhesion-limited]" : "");
  const auto& p = j["peak"];
  std::printf("peak linearised traction-force amplitude %.1f N (order %d f1) at %.2f km/h\n",
              p["traction_amplitude_n"].get<double>(), p["order"].get<int>(), p["speed_kmh"].get<double>());
  std::printf("diagram -> %s, crossings -> %s\n", j["csv"].get<std::string>().c_str(),
              j["crossings_csv"].get<std::string>().c_str());
}

}  // namespace

AnalysisCommand campbellCommand() {
  return AnalysisCommand{AnalysisKind::kCampbell, OperatingPointKind::kSpeed, false, false, false, {}, printCampbell};
}

int runCampbell(const std::vector<std::string>& argv) {
  refuseOperatingPointOptions(argv, "campbell", "--speeds V1:V2:N");
  return runAnalysisCommand(campbellCommand(), argv);
}

}  // namespace wheelset::cli
