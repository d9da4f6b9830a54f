#include <cstdio>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

void printTrack(const nlohmann::json& j) {
  for (const auto& [name, p] : j["presets"].items())
    std::printf("%s pads (%s damping): static %.3g m/N; rail on pad %.1f Hz, sleeper on ballast %.1f Hz, "
                "anti-resonance %.1f Hz, cut-on %.1f / %.1f Hz -> %s\n",
                name.c_str(), p["damping"].get<std::string>().c_str(), p["static_receptance_m_per_N"].get<double>(),
                p["rail_on_pad_hz"].get<double>(), p["sleeper_on_ballast_hz"].get<double>(),
                p["sleeper_antiresonance_hz"].get<double>(), p["lower_cut_on_hz"].get<double>(),
                p["upper_cut_on_hz"].get<double>(), p["csv"].get<std::string>().c_str());
}

void printFrf(const nlohmann::json& j) {
  const auto pct = [](double ours, double thesis) { return 100.0 * (ours / thesis - 1.0); };
  for (const auto& [name, p] : j["presets"].items()) {
    const double on_track = p["wheelset_on_track_hz"].get<double>(), on_track_thesis = p["wheelset_on_track_published_hz"].get<double>();
    const double anti = p["rail_antiresonance_hz"].get<double>(), closed = p["rail_antiresonance_closed_form_hz"].get<double>();
    const double anti_thesis = p["rail_antiresonance_published_hz"].get<double>();
    std::printf("%s pads: bogie bounce %.2f Hz, roll %.2f Hz (thesis 4-5 Hz); wheelset on track %.1f Hz (thesis ~%.0f Hz, "
                "%+.1f %%); rail anti-resonance %.1f Hz (thesis ~%.0f Hz, %+.1f %%; closed form %.1f Hz, %+.1f %%) -> %s\n",
                name.c_str(), p["bogie_bounce_hz"].get<double>(), p["bogie_roll_hz"].get<double>(), on_track, on_track_thesis,
                pct(on_track, on_track_thesis), anti, anti_thesis, pct(anti, anti_thesis), closed, pct(closed, anti_thesis),
                p["csv"].get<std::string>().c_str());
  }
  std::printf("deviations from the thesis: README, \"Vertical interaction (MODEL.md §4)\" (track parameters are estimates) "
              "and \"Calibrated set\" (stage 1b meets 40 / 36 Hz and 200 / 150 Hz)\n");
}

AnalysisCommand vertical(AnalysisKind kind, std::function<void(const nlohmann::json&)> print) {
  AnalysisCommand c{kind, OperatingPointKind::kSpeed, true, true, true, {}, std::move(print)};
  return c;
}

}  // namespace

AnalysisCommand trackCommand() { return vertical(AnalysisKind::kTrack, printTrack); }

AnalysisCommand frfCommand() { return vertical(AnalysisKind::kFrf, printFrf); }

int runTrack(const std::vector<std::string>& argv) { return runAnalysisCommand(trackCommand(), argv); }

int runFrf(const std::vector<std::string>& argv) { return runAnalysisCommand(frfCommand(), argv); }

}  // namespace wheelset::cli
