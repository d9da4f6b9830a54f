// wheelset identify: fit parameter-file keys and numeric case fields to measurement files
// (issue 8 §3). A front-end only: the measurements are parsed, the models evaluated and the fit
// made by the optimiser library (wheelset/optimiser/identification.hpp).
#include <cmath>
#include <iostream>

#include "case_options.hpp"
#include "commands.hpp"
#include "progress_line.hpp"
#include "wheelset/optimiser/identification.hpp"
#include "wheelset/validation.hpp"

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
    "KIND: rail (the case's --pads), rail-elastic, rail-rigid, torsion-wheel1|wheel2|crown,\n"
    "      bending-sym-wheel1|wheel2, bending-anti-wheel1|wheel2, frequencies, axle-box.\n"
    "FILE: CSV with '#' comment lines and a header naming each column's quantity and unit:\n"
    "  responses    frequency_hz,<magnitude>[,phase_rad][,sigma_rel][,sigma_phase_rad], <magnitude> one of\n"
    "               receptance_m_per_n, mobility_m_per_n_s, accelerance_m_per_n_s2 (torsion: _rad_per_n_m,\n"
    "               _rad_per_n_m_s, _rad_per_n_m_s2); magnitudes fitted as ln|.|, phases wrapped\n"
    "  frequencies  quantity,value_hz,sigma_hz (quantities: torsion_1, torsion_2, bending_1, bending_2,\n"
    "               bending_axle_boxes_1|2, and bogie_bounce, bogie_roll, wheelset_on_track,\n"
    "               rail_antiresonance, sleeper_antiresonance, rail_cut_on_lower|upper with an optional\n"
    "               _elastic|_rigid suffix)\n"
    "  axle-box     speed_m_s,wheel,acceleration_rms_m_s2[,sigma_rel]\n"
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

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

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
  auto line = [&progress](int iteration, double cost, int evaluations) {
    const double s = progress.elapsedSeconds();
    return "iteration " + std::to_string(iteration) + "  cost " + formatValue(cost) + "  evaluations " +
           std::to_string(evaluations) + "  (" + std::to_string(static_cast<int>(s > 0 ? evaluations / s : 0)) +
           " evaluations/s)";
  };
  o.progress = [&progress, &line](const optimiser::FitProgress& p) {
    progress.update(line(p.iteration, p.cost, p.evaluations));
    return true;
  };
  const optimiser::IdentificationResult r = optimiser::identify(base, data, free, o);
  progress.update(line(r.iterations, r.cost, r.evaluations) + "  " + std::string(toString(r.status)), true);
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
    nlohmann::json params = nlohmann::json::object();
    nlohmann::json names = nlohmann::json::array();
    for (const auto& p : r.parameters) {
      names.push_back(p.name);
      params[p.name] = {{"value", p.value},         {"std", number(p.std_dev)}, {"identifiable", p.identifiable},
                        {"start", p.start},         {"lower", number(p.lower)}, {"upper", number(p.upper)},
                        {"log_scale", p.log_scale}, {"at_bound", p.at_bound}};
    }
    nlohmann::json corr = nlohmann::json::array();
    for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index k = 0; k < r.correlation.cols(); ++k) row.push_back(number(r.correlation(i, k)));
      corr.push_back(row);
    }
    nlohmann::json res = nlohmann::json::array();
    for (const auto& row : r.residuals)
      res.push_back({{"measurement", row.measurement}, {"quantity", row.quantity}, {"frequency_hz", number(row.frequency_hz)},
                     {"speed_m_s", number(row.speed_m_s)}, {"measured", row.measured}, {"model", row.model},
                     {"residual", row.residual}});
    nlohmann::json meas = nlohmann::json::array();
    for (const auto& m : data)
      meas.push_back({{"kind", m.kind}, {"file", m.origin}, {"description", m.description}, {"residuals", m.residualCount()}});
    nlohmann::json j = {{"status", toString(r.status)},
                        {"message", r.message},
                        {"parameters", params},
                        {"correlation", {{"names", names}, {"matrix", corr}}},
                        {"residuals", res},
                        {"cost", r.cost},
                        {"initial_cost", number(r.initial_cost)},
                        {"cost_history", r.cost_history},
                        {"iterations", r.iterations},
                        {"evaluations", r.evaluations},
                        {"seconds", r.seconds},
                        {"singular_values", r.singular_values},
                        {"derived", r.derived},
                        {"measurements", meas},
                        {"case", r.fitted_case.toJson()},
                        {"out", a.has("out") ? nlohmann::json(a.text("out", "")) : nlohmann::json(nullptr)}};
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << "identification: " << toString(r.status) << (r.message.empty() ? "" : " (" + r.message + ")") << ", cost "
              << r.initial_cost << " -> " << r.cost << ", " << r.iterations << " iterations, " << r.evaluations
              << " evaluations, " << r.seconds << " s\n";
    for (const auto& p : r.parameters)
      std::cout << "  " << p.name << " = " << p.value << " +- " << p.std_dev
                << (p.identifiable ? "" : "  (not identifiable)") << (p.at_bound ? "  (at a bound)" : "") << '\n';
  }
  return r.status == optimiser::FitStatus::kConverged || r.status == optimiser::FitStatus::kMaxIterations ? 0 : 1;
}

}  // namespace wheelset::cli
