#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "drive_common.hpp"
#include "vertical_common.hpp"
#include "wheelset/validation.hpp"

namespace wheelset::cli {

namespace {

// Published RMS at the adhesion limit (MODEL.md §6), damping degrees 0.1: traction force,
// motor torque, friction wheel 1, friction wheel 2.
constexpr double kPublishedRigid[kDriveOutputs] = {1337.0, 351.0, 914.0, 800.0};
constexpr double kPublishedElastic[kDriveOutputs] = {1445.0, 374.0, 755.0, 634.0};

AdhesionLimitOptions caseOptions(const Args& a, const ParameterTable& t, PadPreset pads) {
  AdhesionLimitOptions o;
  o.parameters = &t;
  o.pads = pads;
  o.condition = railCondition(a);
  if (a.has("coupling-damping")) o.coupling_damping_degree = a.number("coupling-damping", 0.0);
  if (a.has("guidance-damping")) o.guidance_damping_degree = a.number("guidance-damping", 0.0);
  if (a.has("guidance-stiffness")) o.guidance_stiffness_n_m = a.number("guidance-stiffness", 0.0);
  o.wheelset = loadWheelset(a, t);  // --wear, --crown-position
  if (a.has("mu-s")) o.static_friction = a.number("mu-s", 0.0);
  const int seed = a.integer("seed", 1);
  require(seed >= 0, "--seed", seed, "--seed >= 0");
  o.seed = static_cast<std::uint64_t>(seed);
  o.equal_phases = a.flag("equal-phases");
  o.line_spacing_hz = a.number("df", o.line_spacing_hz);
  o.max_frequency_hz = a.number("fmax", o.max_frequency_hz);
  return o;
}

void writeSpectra(const std::string& path, const LinearForcedResponse* lin, const ForcedResponse* time, double f_max) {
  std::ofstream f(path);
  if (!f) throw ValidationError("--out-dir", "'" + path + "'", "output file is writable");
  f.precision(10);
  if (lin) {
    f << "# " << lin->method << "\nfrequency_hz";
    for (int c = 0; c < kDriveOutputs; ++c) f << ',' << kDriveOutputNames[c] << "_amplitude_" << kDriveOutputUnits[c];
    f << '\n';
    for (std::size_t n = 0; n < lin->frequency_hz.size(); ++n) {
      f << lin->frequency_hz[n];
      for (int c = 0; c < kDriveOutputs; ++c) f << ',' << std::abs(lin->lines[c][n]);
      f << '\n';
    }
    return;
  }
  f << "# " << time->method << "\nfrequency_hz";
  for (int c = 0; c < kDriveOutputs; ++c) f << ',' << kDriveOutputNames[c] << "_amplitude_" << kDriveOutputUnits[c];
  f << '\n';
  const auto& s0 = time->channels[0].spectrum;
  for (std::size_t k = 1; k < s0.frequency_hz.size() && s0.frequency_hz[k] <= f_max; ++k) {
    f << s0.frequency_hz[k];
    for (int c = 0; c < kDriveOutputs; ++c) f << ',' << time->channels[c].spectrum.amplitude[k];
    f << '\n';
  }
}

}  // namespace

int runForced(const std::vector<std::string>& argv) {
  std::set<std::string> opts = {"params", "wear", "crown-position", "condition", "mu-s", "coupling-damping",
                                "guidance-damping", "guidance-stiffness", "pads", "seed", "df", "fmax", "method",
                                "duration", "transient", "time-step", "out-dir"};
  const Args a(argv, opts, {"json", "equal-phases"});
  const ParameterTable t = loadTable(a);
  const std::string method = a.text("method", "both");
  if (method != "time" && method != "linear" && method != "both")
    throw ValidationError("--method", "'" + method + "'", "--method is time, linear or both");
  if (method == "linear")
    for (const char* o : {"duration", "transient", "time-step"})
      if (a.has(o)) throw ValidationError(std::string("--") + o, a.text(o, ""), "applies to --method time or both");
  nlohmann::json j;
  for (PadPreset pads : padPresets(a)) {
    const AdhesionLimitCase c = adhesionLimitCase(caseOptions(a, t, pads));
    const double* pub = pads == PadPreset::kRigid ? kPublishedRigid : kPublishedElastic;
    nlohmann::json p = {{"model", c.model.description()},
                        {"static_friction", c.static_friction},
                        {"speed_m_s", c.speed_m_s},
                        {"speed_kmh", c.speed_m_s * 3.6},
                        {"regime", regimeJson(c.regime)},
                        {"contact_force_rms_n", {c.loads.rms(VerticalOutput::kContactForce, 0),
                                                 c.loads.rms(VerticalOutput::kContactForce, 1)}}};
    const std::string stem = std::string(toString(pads));
    if (method != "time") {
      const LinearForcedResponse lin = linearForcedResponse(c.model, c.regime, c.loads);
      const std::string path = outputFile(a, "drive_spectra_linear_" + stem + ".csv");
      writeSpectra(path, &lin, nullptr, 0);
      p["linear"] = {{"method", lin.method}, {"csv", path}};
      for (int k = 0; k < kDriveOutputs; ++k) p["linear"]["rms"][kDriveOutputNames[k]] = lin.rms[k];
    }
    if (method != "linear") {
      ForcedResponseOptions fo;
      fo.time_step_s = a.number("time-step", fo.time_step_s);
      fo.transient_s = a.number("transient", fo.transient_s);
      fo.record_s = a.number("duration", 30.0) - fo.transient_s;
      requirePositive("--duration minus --transient", fo.record_s);
      const ForcedResponse tr = forcedResponse(c.model, c.regime, c.loads, fo);
      const std::string path = outputFile(a, "drive_spectra_time_" + stem + ".csv");
      writeSpectra(path, nullptr, &tr, caseOptions(a, t, pads).max_frequency_hz);
      p["time"] = {{"method", tr.method},
                   {"csv", path},
                   {"loss_of_contact_fraction", {tr.contact_loss[0].fraction, tr.contact_loss[1].fraction}},
                   {"min_wheel_load_n", {tr.contact_loss[0].min_load_n, tr.contact_loss[1].min_load_n}}};
      warnContactLoss(stem + " pads, time domain", tr.contact_loss[0].fraction, tr.contact_loss[1].fraction);
      for (int k = 0; k < kDriveOutputs; ++k) {
        p["time"]["rms"][kDriveOutputNames[k]] = tr.channels[k].rms;
        p["time"]["mean"][kDriveOutputNames[k]] = tr.channels[k].mean;
      }
    }
    for (int k = 0; k < kDriveOutputs; ++k) p["published_rms"][kDriveOutputNames[k]] = pub[k];
    j["presets"][stem] = p;
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  for (const auto& [name, p] : j["presets"].items()) {
    std::printf("%s pads: adhesion limit with mu_s = %.4f at %.2f km/h, creepage %.5f; contact-force RMS %.0f / %.0f N\n",
                name.c_str(), p["static_friction"].get<double>(), p["speed_kmh"].get<double>(),
                p["regime"]["creepage"].get<double>(), p["contact_force_rms_n"][0].get<double>(),
                p["contact_force_rms_n"][1].get<double>());
    for (int k = 0; k < kDriveOutputs; ++k) {
      std::printf("  %-16s RMS", kDriveOutputNames[k]);
      if (p.contains("linear")) std::printf("  linear %9.1f", p["linear"]["rms"][kDriveOutputNames[k]].get<double>());
      if (p.contains("time")) std::printf("  time %9.1f", p["time"]["rms"][kDriveOutputNames[k]].get<double>());
      std::printf("  published %7.1f %s\n", p["published_rms"][kDriveOutputNames[k]].get<double>(), kDriveOutputUnits[k]);
    }
  }
  return 0;
}

}  // namespace wheelset::cli
