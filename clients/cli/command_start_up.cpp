// `wheelset start-up`: the locomotive's start-up on its rail under traction and anti-slip
// control (MODEL.md §5b), and its text print: the outcome, the key outputs, the events and the
// critical speeds passed.
#include <cstdio>
#include <string>

#include "analysis_command.hpp"
#include "commands.hpp"
#include "converter_common.hpp"

namespace wheelset::cli {

namespace {

constexpr double kKmhPerMPerS = 3.6;

double number(const nlohmann::json& j, const char* key) { return j[key].get<double>(); }

void printOutcome(const nlohmann::json& j) {
  const auto& o = j["outputs"];
  const auto& opt = j["options"];
  std::printf("start-up from %.1f to %.1f km/h (anti-slip %s, converter harmonics %s, rough rails %s), %.0f t per "
              "driven wheelset, gradient %.4g\n",
              number(opt, "from_speed_m_s") * kKmhPerMPerS, number(opt, "to_speed_m_s") * kKmhPerMPerS,
              opt["anti_slip"].get<bool>() ? "on" : "off", opt["harmonics"].get<bool>() ? "on" : "off",
              opt["rough_rails"].get<bool>() ? "on" : "off", number(j["train"], "equivalent_mass_kg") / 1e3,
              number(j["train"], "gradient"));
  if (o["target_reached"].get<bool>())
    std::printf("reached %.1f km/h in %.2f s over %.1f m (mean acceleration %.4f m/s^2)\n", number(o, "final_speed_kmh"),
                number(o, "time_to_target_s"), number(o, "distance_m"), number(o, "mean_acceleration_m_s2"));
  else if (o["wheel_spin"].get<bool>())
    std::printf("WHEEL SPIN at %.1f km/h after %.2f s over %.1f m: the run stopped there\n", number(o, "final_speed_kmh"),
                number(o, "duration_s"), number(o, "distance_m"));
  else
    std::printf("target not reached: %.1f km/h at the duration limit %.2f s (--max-duration), %.1f m\n",
                number(o, "final_speed_kmh"), number(o, "duration_s"), number(o, "distance_m"));
}

void printOutputs(const nlohmann::json& o) {
  std::printf("  traction force   peak %9.1f N     variation RMS %8.1f N     (about its 0.5 s moving mean)\n",
              number(o, "traction_force_peak_n"), number(o, "traction_force_variation_rms_n"));
  std::printf("  coupling torque  peak %9.1f N m   variation RMS %8.1f N m\n", number(o, "coupling_torque_peak_nm"),
              number(o, "coupling_torque_variation_rms_nm"));
  std::printf("  mean creepage    peak %.5f; %.3f s on the descending branch\n", number(o, "creepage_peak"),
              number(o, "descending_branch_time_s"));
  std::printf("  stick-slip       %d bursts, peak traction amplitude %.1f N\n", o["stick_slip_bursts"].get<int>(),
              number(o, "stick_slip_peak_amplitude_n"));
  std::printf("  anti-slip        %d interventions, %.3f s active, lowest torque factor %.3f\n",
              o["anti_slip_interventions"].get<int>(), number(o, "anti_slip_time_s"), number(o, "min_torque_factor"));
  std::printf("  energy balance   residual %.2e of the motor's work\n", number(o, "energy_balance_residual"));
}

void printStartUp(const nlohmann::json& j) {
  std::printf("%s\n", j["model"].get<std::string>().c_str());
  printOutcome(j);
  printOutputs(j["outputs"]);
  std::string counts;
  for (const auto& [kind, n] : j["event_counts"].items())
    counts += (counts.empty() ? "" : ", ") + kind + " " + std::to_string(n.get<int>());
  std::printf("events: %s\n", counts.empty() ? "none" : counts.c_str());
  const auto& passed = j["critical_speeds_passed"];
  if (passed.empty()) std::printf("critical speeds passed: none (no 6 f1 or 12 f1 crossing in the speed range run)\n");
  else std::printf("critical speeds passed (Campbell crossings, linearised amplitudes):\n");
  for (const auto& x : passed) {
    char when[64] = "not reached in the run";
    if (x["time_s"].is_number()) std::snprintf(when, sizeof when, "passed at t = %.2f s", x["time_s"].get<double>());
    std::printf("  %2d f1 x %-11s at %7.2f km/h (%s)  %7.2f Hz  traction %9.4g N, coupling %9.4g N m\n",
                x["order"].get<int>(), x["mode"].get<std::string>().c_str(), number(x, "speed_kmh"), when,
                number(x, "frequency_hz"), number(x, "linearised_traction_amplitude_n"),
                number(x, "linearised_coupling_amplitude_nm"));
  }
  std::printf("history -> %s, events -> %s\n", j["history_csv"].get<std::string>().c_str(),
              j["events_csv"].get<std::string>().c_str());
}

}  // namespace

AnalysisCommand startUpCommand() {
  return AnalysisCommand{AnalysisKind::kStartUp, OperatingPointKind::kSpeed, true, false, false, {}, printStartUp};
}

int runStartUp(const std::vector<std::string>& argv) {
  refuseOperatingPointOptions(argv, "start-up", "--from-speed and --to-speed");
  // The forced response's record options: a start-up runs until --to-speed or --max-duration.
  refuseOptions(argv, {"--duration", "--transient"},
                "start-up runs until --to-speed or --max-duration (the forced response's record options do not apply)");
  return runAnalysisCommand(startUpCommand(), argv);
}

}  // namespace wheelset::cli
