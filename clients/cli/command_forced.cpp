#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "drive_common.hpp"
#include "vertical_common.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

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
  std::set<std::string> opts = caseOptionNames();
  opts.insert("method");
  const Args a(argv, opts, caseFlagNames());
  const std::string method = a.text("method", "both");
  if (method != "time" && method != "linear" && method != "both")
    throw ValidationError("--method", "'" + method + "'", "--method is time, linear or both");
  if (method == "linear")
    for (const char* o : {"duration", "transient", "time-step"})
      if (a.has(o)) throw ValidationError(std::string("--") + o, a.text(o, ""), "applies to --method time or both");
  AnalysisCase base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  // --pads (default both); a --case file without --pads keeps its own preset.
  const std::vector<PadPreset> presets = !a.has("pads") && a.has("case") ? std::vector<PadPreset>{base.pads} : padPresets(a);
  std::vector<CaseOutput> outputs = {CaseOutput::kContactForceWheel1Rms, CaseOutput::kContactForceWheel2Rms};
  if (method != "time")
    outputs.insert(outputs.end(), {CaseOutput::kTractionForceRms, CaseOutput::kMotorTorqueRms,
                                   CaseOutput::kFrictionWheel1Rms, CaseOutput::kFrictionWheel2Rms});
  if (method != "linear")
    outputs.insert(outputs.end(), {CaseOutput::kTractionForceRmsTime, CaseOutput::kMotorTorqueRmsTime,
                                   CaseOutput::kFrictionWheel1RmsTime, CaseOutput::kFrictionWheel2RmsTime});
  CaseEvaluator evaluator;
  nlohmann::json j;
  for (PadPreset pads : presets) {
    AnalysisCase c = base;
    c.pads = pads;
    const CaseEvaluation e = evaluator.evaluate(c, outputs);
    const bool reference_point = c.operating_point == OperatingPointKind::kAdhesionLimit && !c.static_friction;
    nlohmann::json p = {{"case", c.toJson()},
                        {"model", e.model},
                        {"static_friction", e.static_friction},
                        {"speed_m_s", e.speed_m_s},
                        {"speed_kmh", e.speed_m_s * 3.6},
                        {"regime", regimeJson(e.regime)},
                        {"outputs", e.values},
                        {"contact_force_rms_n", {e.values.at("contact_force_wheel1_rms_n"),
                                                 e.values.at("contact_force_wheel2_rms_n")}}};
    const std::string stem = std::string(toString(pads));
    if (e.linear) {
      const std::string path = outputFile(a, "drive_spectra_linear_" + stem + ".csv");
      writeSpectra(path, &*e.linear, nullptr, 0);
      p["linear"] = {{"method", e.linear->method}, {"csv", path}};
      for (int k = 0; k < kDriveOutputs; ++k) p["linear"]["rms"][kDriveOutputNames[k]] = e.linear->rms[k];
    }
    if (e.time) {
      const ForcedResponse& tr = *e.time;
      const std::string path = outputFile(a, "drive_spectra_time_" + stem + ".csv");
      writeSpectra(path, nullptr, &tr, c.max_frequency_hz);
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
    // The published RMS belong to the thesis's case: the adhesion limit, damping degrees 0.1.
    if (reference_point) {
      const double* pub = pads == PadPreset::kRigid ? published::kForcedRmsRigidPads : published::kForcedRmsElasticPads;
      for (int k = 0; k < kDriveOutputs; ++k) p["published_rms"][kDriveOutputNames[k]] = pub[k];
    }
    j["presets"][stem] = p;
  }
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  for (const auto& [name, p] : j["presets"].items()) {
    std::printf("%s pads: %s with mu_s = %.4f at %.2f km/h, creepage %.5f [%s]; contact-force RMS %.0f / %.0f N\n",
                name.c_str(), p["case"]["operating_point"].get<std::string>().c_str(),
                p["static_friction"].get<double>(), p["speed_kmh"].get<double>(), p["regime"]["creepage"].get<double>(),
                p["regime"]["branch"].get<std::string>().c_str(), p["contact_force_rms_n"][0].get<double>(),
                p["contact_force_rms_n"][1].get<double>());
    for (int k = 0; k < kDriveOutputs; ++k) {
      std::printf("  %-16s RMS", kDriveOutputNames[k]);
      if (p.contains("linear")) std::printf("  linear %9.1f", p["linear"]["rms"][kDriveOutputNames[k]].get<double>());
      if (p.contains("time")) std::printf("  time %9.1f", p["time"]["rms"][kDriveOutputNames[k]].get<double>());
      if (p.contains("published_rms"))
        std::printf("  published %7.1f", p["published_rms"][kDriveOutputNames[k]].get<double>());
      std::printf(" %s\n", kDriveOutputUnits[k]);
    }
  }
  return 0;
}

}  // namespace wheelset::cli
