#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "vertical_common.hpp"
#include "wheelset/numerics/signal_analysis.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

std::set<std::string> excitationOptions() {
  auto o = verticalOptionNames();
  o.insert({"speed", "roughness", "roughness-column", "df", "fmax", "seed"});
  return o;
}

void writeSpectraCsv(const std::string& path, const VerticalSpectra& s, const Excitation& e) {
  std::ofstream f(path);
  if (!f) throw ValidationError("--out-dir", "'" + path + "'", "output file is writable");
  f << "# " << s.description << "\n# one-sided line amplitudes: x(t) = sum |X| cos(2 pi f t + phase)\n";
  f << "frequency_hz,roughness_amplitude_m";
  for (VerticalOutput o : kVerticalOutputs)
    for (int w = 1; w <= 2; ++w)
      f << ',' << toString(o) << "_wheel" << w << "_amplitude_" << unitOf(o) << ',' << toString(o) << "_wheel" << w
        << "_phase_rad";
  f << '\n';
  f.precision(10);
  for (std::size_t i = 0; i < s.frequency_hz.size(); ++i) {
    f << s.frequency_hz[i] << ',' << e.lines.amplitude_m[i];
    for (VerticalOutput o : kVerticalOutputs)
      for (int w = 0; w < 2; ++w) f << ',' << std::abs(s.at(o, w)[i]) << ',' << std::arg(s.at(o, w)[i]);
    f << '\n';
  }
}

nlohmann::json rmsJson(const VerticalSpectra& s) {
  nlohmann::json j;
  for (VerticalOutput o : kVerticalOutputs)
    j[std::string(toString(o)) + "_" + std::string(unitOf(o))] = {s.rms(o, 0), s.rms(o, 1)};
  return j;
}

}  // namespace

int runSpectra(const std::vector<std::string>& argv) {
  const Args a(argv, excitationOptions(), {"json", "undamped", "equal-phases"});
  const ParameterTable t = loadTable(a);
  const Excitation e = excitation(a);
  nlohmann::json j = {{"wheelset", describeWheelset(loadWheelset(a, t), t)}, {"excitation", excitationJson(e)}};
  for (PadPreset pads : padPresets(a)) {
    const VerticalInteraction m = verticalModel(a, t, pads);
    const VerticalSpectra s = responseSpectra(m, e.lines, e.phases);
    const std::string path = outputPath(a, "vertical_spectra", pads);
    writeSpectraCsv(path, s, e);
    // The linear model assumes permanent contact: say how often a Gaussian load would lose it.
    const double q0 = m.staticWheelLoad();
    const nlohmann::json loss = {gaussianContactLossFraction(q0, s.rms(VerticalOutput::kContactForce, 0)),
                                 gaussianContactLossFraction(q0, s.rms(VerticalOutput::kContactForce, 1))};
    j["presets"][std::string(toString(pads))] = {
        {"csv", path}, {"model", m.description()}, {"rms", rmsJson(s)}, {"contact_loss_fraction_gaussian", loss}};
    warnContactLoss(std::string(toString(pads)) + " pads (Gaussian estimate)", loss[0].get<double>(), loss[1].get<double>());
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::printf("excitation: %s at %.1f km/h, %zu lines, seed %d\n", e.lines.provenance.c_str(), e.lines.speed_m_s * 3.6,
              e.lines.frequency_hz.size(), a.integer("seed", 1));
  for (const auto& [name, p] : j["presets"].items()) {
    std::printf("%s pads (RMS, wheel 1 / wheel 2) -> %s\n", name.c_str(), p["csv"].get<std::string>().c_str());
    for (const auto& [k, v] : p["rms"].items()) std::printf("  %-34s %.4g / %.4g\n", k.c_str(), v[0].get<double>(), v[1].get<double>());
  }
  return 0;
}

int runForces(const std::vector<std::string>& argv) {
  auto options = excitationOptions();
  options.insert({"duration", "sample-rate"});
  const Args a(argv, options, {"json", "undamped", "equal-phases"});
  const ParameterTable t = loadTable(a);
  const Excitation e = excitation(a);
  const TimeGrid grid{a.number("sample-rate", 10000.0), a.number("duration", 5.0)};
  grid.validate();
  nlohmann::json j = {{"wheelset", describeWheelset(loadWheelset(a, t), t)}, {"excitation", excitationJson(e)},
                      {"sample_rate_hz", grid.sample_rate_hz}, {"duration_s", grid.duration_s}};
  for (PadPreset pads : padPresets(a)) {
    const VerticalInteraction m = verticalModel(a, t, pads);
    const VerticalSpectra s = responseSpectra(m, e.lines, e.phases);
    const ContactForceSeries q = contactForceSeries(s, m.staticWheelLoad(), grid);
    const std::string path = outputPath(a, "contact_forces", pads);
    std::ofstream f(path);
    if (!f) throw ValidationError("--out-dir", "'" + path + "'", "output file is writable");
    f << "# " << s.description << "\ntime_s,q1_n,q2_n\n";
    f.precision(10);
    for (std::size_t i = 0; i < q.wheel1_n.size(); ++i)
      f << static_cast<double>(i) / grid.sample_rate_hz << ',' << q.wheel1_n[i] << ',' << q.wheel2_n[i] << '\n';
    nlohmann::json wheels = nlohmann::json::array();
    for (int w = 0; w < 2; ++w) {
      const std::vector<double>& x = w == 0 ? q.wheel1_n : q.wheel2_n;
      wheels.push_back({{"mean_n", mean(x)},
                        {"rms_variation_n", rmsVariation(x)},
                        {"min_n", q.loss[w].min_load_n},
                        {"max_n", *std::max_element(x.begin(), x.end())},
                        {"loss_of_contact_fraction", q.loss[w].fraction}});
    }
    warnContactLoss(std::string(toString(pads)) + " pads", q.loss[0].fraction, q.loss[1].fraction);
    j["presets"][std::string(toString(pads))] = {{"csv", path}, {"model", m.description()}, {"wheels", wheels}};
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  for (const auto& [name, p] : j["presets"].items())
    for (int w = 0; w < 2; ++w) {
      const auto& q = p["wheels"][w];
      std::printf("%s pads, wheel %d: Q = %.1f kN mean, %.3f kN RMS variation, %.1f .. %.1f kN -> %s\n", name.c_str(),
                  w + 1, q["mean_n"].get<double>() / 1e3, q["rms_variation_n"].get<double>() / 1e3,
                  q["min_n"].get<double>() / 1e3, q["max_n"].get<double>() / 1e3, p["csv"].get<std::string>().c_str());
    }
  return 0;
}

}  // namespace wheelset::cli
