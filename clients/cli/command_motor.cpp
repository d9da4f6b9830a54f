// `wheelset motor`: the converter-fed motor's torque-speed family (MODEL.md §5b), one curve per
// supply frequency, and its text print.
#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

void printMotor(const nlohmann::json& j) {
  const auto& law = j["supply_law"];
  std::printf("converter-fed motor: p = %d, base %.2f Hz / %.0f V, boost %.3g, R1/X %.3g; nominal supply %.2f Hz\n",
              law["pole_pairs"].get<int>(), law["base_frequency_hz"].get<double>(), law["base_phase_voltage_v"].get<double>(),
              law["voltage_boost"].get<double>(), law["stator_resistance_ratio"].get<double>(),
              law["nominal_supply_frequency_hz"].get<double>());
  for (const auto& c : j["curves"]) {
    const auto& b = c["breakdown"];
    std::printf("  f1 %7.2f Hz  U1 %7.1f V  sync %7.1f rpm (%6.1f km/h)  breakdown %6.2f kN m at the wheelset, "
                "slip frequency %.3f Hz, at %7.1f rpm (%6.1f km/h)\n",
                c["supply_frequency_hz"].get<double>(), c["supply_voltage_v"].get<double>(),
                c["synchronous_speed_rpm"].get<double>(), c["synchronous_train_speed_kmh"].get<double>(),
                b["torque_wheelset_nm"].get<double>() / 1e3, b["slip_frequency_hz"].get<double>(),
                b["rotor_speed_rpm"].get<double>(), b["train_speed_kmh"].get<double>());
  }
  std::printf("torque against speed -> %s (compare thesis §6.2 Fig. 47 by shape: its stand motor is not this one)\n",
              j["csv"].get<std::string>().c_str());
}

}  // namespace

AnalysisCommand motorCommand() {
  return AnalysisCommand{AnalysisKind::kMotor, OperatingPointKind::kSpeed, false, false, false, {}, printMotor};
}

int runMotor(const std::vector<std::string>& argv) { return runAnalysisCommand(motorCommand(), argv); }

}  // namespace wheelset::cli
