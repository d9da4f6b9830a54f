#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"
#include "wheelset/drive/drive_linear.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

void printForced(const nlohmann::json& j) {
  for (const auto& [name, p] : j["presets"].items()) {
    std::printf("%s pads: %s with mu_s = %.4f at %.2f km/h, creepage %.5f [%s]; contact-force RMS %.0f / %.0f N\n",
                name.c_str(), p["case"]["operating_point"].get<std::string>().c_str(),
                p["static_friction"].get<double>(), p["speed_kmh"].get<double>(), p["regime"]["creepage"].get<double>(),
                p["regime"]["branch"].get<std::string>().c_str(), p["contact_force_rms_n"][0].get<double>(),
                p["contact_force_rms_n"][1].get<double>());
    for (int k = 0; k < kDriveOutputs; ++k) {
      const std::string name = kDriveOutputNames[k];
      std::printf("  %-16s RMS", name.c_str());
      if (p.contains("linear")) std::printf("  linear %9.1f", p["linear"]["rms"][name].get<double>());
      if (p.contains("time")) std::printf("  time %9.1f", p["time"]["rms"][name].get<double>());
      std::printf(" %-4s", kDriveOutputUnits[k]);
      // The thesis's "motor torque" compared with both readings: the electromagnetic torque iC_m
      // (motor_torque) and the torque the coupling transmits iT_a (coupling_torque, the reading the
      // calibration chose, README "Calibrated set").
      const std::string published = name == "coupling_torque" ? "motor_torque" : name;
      if (p.contains("published_rms") && p["published_rms"].contains(published)) {
        const double thesis = p["published_rms"][published].get<double>();
        const double ours = p.contains("linear") ? p["linear"]["rms"][name].get<double>() : p["time"]["rms"][name].get<double>();
        std::printf("  thesis %7.1f (%s %+.1f %%)", thesis, p.contains("linear") ? "linear" : "time",
                    100.0 * (ours / thesis - 1.0));
        if (name == "motor_torque") std::printf("  [electromagnetic iC_m against the thesis's motor torque]");
        if (name == "coupling_torque") std::printf("  [coupling iT_a against the thesis's motor torque: the calibration's reading]");
      }
      std::printf("\n");
    }
    if (p.contains("harmonics")) {
      std::printf("  converter torque harmonics on the fixed supply f1 = %.3f Hz (a6 %.4g, a12 %.4g)%s\n",
                  p["harmonics"]["supply_frequency_hz"].get<double>(), p["harmonics"]["order6_amplitude"].get<double>(),
                  p["harmonics"]["order12_amplitude"].get<double>(),
                  p.contains("linear") ? "; linearised lines:" : " (in the time domain)");
      if (p.contains("linear"))
        for (const auto& l : p["linear"]["harmonics"]) {
          std::printf("    %2d f1 = %7.2f Hz, torque %7.1f N*m:", l["order"].get<int>(), l["frequency_hz"].get<double>(),
                      l["torque_amplitude_nm"].get<double>());
          for (int k = 0; k < kDriveOutputs; ++k)
            std::printf("  %s %.4g %s", kDriveOutputNames[k], l["amplitude"][kDriveOutputNames[k]].get<double>(),
                        kDriveOutputUnits[k]);
          std::printf("\n");
        }
    }
  }
  std::printf("deviations from the thesis: README, \"Longitudinal drive (MODEL.md §5)\" (forced-response RMS) and "
              "\"Calibrated set\" (stage 2, and which torque the thesis's motor torque is)\n");
}

}  // namespace

AnalysisCommand forcedCommand() {
  return {AnalysisKind::kForced, OperatingPointKind::kAdhesionLimit, true, true, false, {}, printForced};
}

int runForced(const std::vector<std::string>& argv) {
  // The time-domain options mean nothing to a linearised response: refuse them rather than
  // drop them silently.
  for (std::size_t i = 0; i + 1 < argv.size(); ++i)
    if (argv[i] == "--method" && argv[i + 1] == "linear")
      for (std::size_t k = 0; k < argv.size(); ++k)
        for (const char* o : {"--duration", "--transient", "--time-step", "--history"})
          if (argv[k] == o)
            throw ValidationError(o, k + 1 < argv.size() ? argv[k + 1] : "", "applies to --method time or both");
  return runAnalysisCommand(forcedCommand(), argv);
}

}  // namespace wheelset::cli
