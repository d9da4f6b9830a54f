#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

void printSpectra(const nlohmann::json& j) {
  for (const auto& [name, p] : j["presets"].items()) {
    const auto& e = p["excitation"];
    std::printf("excitation: %s at %.1f km/h, %zu lines, seed %llu\n", e["roughness"].get<std::string>().c_str(),
                e["speed_kmh"].get<double>(), e["lines"].get<std::size_t>(),
                static_cast<unsigned long long>(e["seed"].get<std::uint64_t>()));
    std::printf("%s pads (RMS, wheel 1 / wheel 2) -> %s\n", name.c_str(), p["csv"].get<std::string>().c_str());
    for (const auto& [k, v] : p["rms"].items()) std::printf("  %-34s %.4g / %.4g\n", k.c_str(), v[0].get<double>(), v[1].get<double>());
  }
}

void printForces(const nlohmann::json& j) {
  for (const auto& [name, p] : j["presets"].items())
    for (int w = 0; w < 2; ++w) {
      const auto& q = p["wheels"][w];
      std::printf("%s pads, wheel %d: Q = %.1f kN mean, %.3f kN RMS variation, %.1f .. %.1f kN -> %s\n", name.c_str(),
                  w + 1, q["mean_n"].get<double>() / 1e3, q["rms_variation_n"].get<double>() / 1e3,
                  q["min_n"].get<double>() / 1e3, q["max_n"].get<double>() / 1e3, p["csv"].get<std::string>().c_str());
    }
}

}  // namespace

AnalysisCommand spectraCommand() {
  return {AnalysisKind::kSpectra, OperatingPointKind::kSpeed, true, true, true, {}, printSpectra};
}

AnalysisCommand forcesCommand() { return {AnalysisKind::kForces, OperatingPointKind::kSpeed, true, true, true, {}, printForces}; }

int runSpectra(const std::vector<std::string>& argv) { return runAnalysisCommand(spectraCommand(), argv); }

int runForces(const std::vector<std::string>& argv) { return runAnalysisCommand(forcesCommand(), argv); }

}  // namespace wheelset::cli
