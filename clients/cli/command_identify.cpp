// wheelset identify: fit parameter-file keys and numeric case fields to measurement files
// (issue 8 §3). A front-end only: the measurements are parsed, the models evaluated and the fit
// made by the optimiser library (wheelset/optimiser/identification.hpp).
#include <cmath>
#include <iostream>

#include "case_options.hpp"
#include "commands.hpp"
#include "identification_output.hpp"
#include "progress_line.hpp"
#include "wheelset/optimiser/identification.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

const char* kIdentifyUsage =
    "usage: wheelset identify --measurement KIND=FILE [--measurement ...] --free KEY[=LO:HI] [--free ...]\n"
    "                         [--loss none|huber|cauchy] [--loss-scale S] [--threads N] [--max-iterations N]\n"
    "                         [--sigma-rel S] [--fd-step H] [--out FILE.csv] [--residuals FILE.csv] [--json]\n"
    "                         [case options: --case FILE --params FILE --set KEY=VALUE,... --pads --damping\n"
    "                          --wear --crown-position --modes --roughness-offset ...]\n"
    "Fits the free parameters (parameter-file keys or numeric case fields; positive ones in log space,\n"
    "default bounds a decade either side of the case's value) to the measurements, by Ceres.\n"
    "Track damping: hysteretic fits the loss factors; with --damping viscous the coefficients may be\n"
    "freed directly as track.pad_damping_elastic|rigid and track.ballast_damping (N*s/m^2; optional\n"
    "keys, starting from the value matched to the loss factors when the set lacks them).\n"
    "KIND: rail (the case's --pads), rail-elastic, rail-rigid, torsion-wheel1|wheel2|crown,\n"
    "      bending-sym-wheel1|wheel2, bending-anti-wheel1|wheel2, frequencies, axle-box, outputs.\n"
    "FILE: CSV with '#' comment lines and a header naming each column's quantity and unit:\n"
    "  responses    frequency_hz,<magnitude>[,phase_rad][,sigma_rel][,sigma_phase_rad], <magnitude> one of\n"
    "               receptance_m_per_n, mobility_m_per_n_s, accelerance_m_per_n_s2 (torsion: _rad_per_n_m,\n"
    "               _rad_per_n_m_s, _rad_per_n_m_s2); magnitudes fitted as ln|.|, phases wrapped\n"
    "  frequencies  quantity,value_hz,sigma_hz (quantities: torsion_1, torsion_2, bending_1, bending_2,\n"
    "               bending_axle_boxes_1|2, and bogie_bounce, bogie_roll, wheelset_on_track,\n"
    "               rail_antiresonance, sleeper_antiresonance, rail_cut_on_lower|upper with an optional\n"
    "               _elastic|_rigid suffix)\n"
    "  axle-box     speed_m_s,wheel,acceleration_rms_m_s2[,sigma_rel]\n"
    "  outputs      output,pads,value[,sigma_rel]: a named case output (e.g. traction_force_rms_n) of the\n"
    "               case with pads elastic|rigid, fitted as ln(value)\n"
    "--out writes the fitted parameter file (fitted keys with provenance 'fit'); --residuals the\n"
    "residual table. Progress on stderr; --json prints parameters {key: {value, std, identifiable}},\n"
    "correlation, residuals, cost, case and status on stdout.\n";

optimiser::RobustLoss parseLoss(const std::string& s) {
  using optimiser::RobustLoss;
  if (s == "none") return RobustLoss::kNone;
  if (s == "huber") return RobustLoss::kHuber;
  if (s == "cauchy") return RobustLoss::kCauchy;
  throw ValidationError("--loss", "'" + s + "'", "--loss is none, huber or cauchy");
}

}  // namespace

std::string identifyUsage() { return kIdentifyUsage; }

int runIdentify(const std::vector<std::string>& argv) {
  for (const std::string& s : argv)
    if (s == "--help") {
      std::cout << kIdentifyUsage;
      return 0;
    }
  std::set<std::string> opts = caseOptionNames();
  opts.insert({"loss", "loss-scale", "threads", "max-iterations", "sigma-rel", "fd-step", "out", "residuals"});
  const Args a(argv, opts, caseFlagNames(), {"measurement", "free"});
  AnalysisCase base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  // caseFromArgs leaves the pads to the commands (several take "both"): one preset here, the one
  // the kind "rail" and the unsuffixed vertical frequencies use.
  if (a.has("pads")) base.pads = parsePadPreset(a.text("pads", ""), "--pads");

  optimiser::IdentificationOptions o;
  o.loss = parseLoss(a.text("loss", "none"));
  o.loss_scale = a.number("loss-scale", o.loss_scale);
  o.threads = a.integer("threads", 0);
  o.max_iterations = a.integer("max-iterations", o.max_iterations);
  o.default_sigma_rel = a.number("sigma-rel", o.default_sigma_rel);
  if (a.has("fd-step")) o.fd_relative_step = a.number("fd-step", 0.0);

  std::vector<optimiser::Measurement> data;
  for (const std::string& m : a.values("measurement")) {
    const auto eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size())
      throw ValidationError("--measurement", "'" + m + "'", "--measurement is KIND=FILE");
    data.push_back(optimiser::loadMeasurement(m.substr(0, eq), m.substr(eq + 1), o.default_sigma_rel));
  }
  if (data.empty()) throw ValidationError("--measurement", "(missing)", "at least one --measurement KIND=FILE");
  std::vector<optimiser::FreeParameter> free;
  for (const std::string& f : a.values("free")) free.push_back(optimiser::parseFreeParameter(f));
  if (free.empty()) throw ValidationError("--free", "(missing)", "at least one --free KEY[=LO:HI]");

  ProgressLine progress("identify");
  o.progress = fitProgressCallback(progress, "");
  const optimiser::IdentificationResult r = optimiser::identify(base, data, free, o);
  progress.update(fitProgressText(progress, "", r.iterations, r.cost, r.evaluations) + "  " + std::string(toString(r.status)),
                  true);
  progress.finish();

  if (a.has("out")) {
    std::vector<std::string> comments = {"Fitted by wheelset identify (status " + std::string(toString(r.status)) +
                                         ", cost " + formatValue(r.cost) + ") from:"};
    for (const auto& m : data) comments.push_back("  " + m.kind + "=" + m.origin);
    for (const auto& p : r.parameters)
      comments.push_back("  " + p.name + " = " + formatValue(p.value) + " +- " + formatValue(p.std_dev) +
                         (p.identifiable ? "" : " (not identifiable: kept at its start)"));
    optimiser::writeFittedParameters(a.text("out", ""), r, comments);
  }
  if (a.has("residuals")) optimiser::writeResidualTable(a.text("residuals", ""), r);

  if (a.flag("json")) {
    nlohmann::json meas = nlohmann::json::array();
    for (const auto& m : data)
      meas.push_back({{"kind", m.kind}, {"file", m.origin}, {"description", m.description}, {"residuals", m.residualCount()}});
    nlohmann::json j = identificationJson(r);
    j["measurements"] = meas;
    j["out"] = a.has("out") ? nlohmann::json(a.text("out", "")) : nlohmann::json(nullptr);
    std::cout << j.dump(2) << '\n';
  } else {
    printIdentificationSummary(std::cout, r);
  }
  return r.status == optimiser::FitStatus::kConverged || r.status == optimiser::FitStatus::kMaxIterations ? 0 : 1;
}

}  // namespace wheelset::cli
