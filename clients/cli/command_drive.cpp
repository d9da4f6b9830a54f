#include <cstdio>
#include <iostream>
#include <sstream>

#include "local_budget.hpp"
#include "progress_line.hpp"
#include "wheelset/case/work_estimate.hpp"
#include "wheelset/numerics/progress.hpp"
#include "wheelset/optimiser/work_estimate.hpp"
#include "commands.hpp"
#include "analysis_command.hpp"
#include "drive_common.hpp"
#include "remote_client.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

// The thesis's Hopf point over the coupling damping degree (MODEL.md 6), next to ours.
void printThesisHopf(double point, const std::string& which) {
  constexpr double kThesisHopfCoupling = 0.01;
  if (which == "coupling")
    std::printf(" (thesis %.2f, %+.0f %%; README \"Longitudinal drive (MODEL.md §5)\")", kThesisHopfCoupling,
                100.0 * (point / kThesisHopfCoupling - 1.0));
}

void printCreep(const nlohmann::json& j) {
  const std::string condition = j["condition"].get<std::string>();
  if (j["adhesion_limit_found"].get<bool>())
    std::printf("creep curve (%s): c11 = %.3f, adhesion limit s = %.5f, F = %.1f N (%.3f Q0) -> %s\n", condition.c_str(),
                j["kalker_c11"].get<double>(), j["adhesion_creepage"].get<double>(), j["adhesion_force_n"].get<double>(),
                j["adhesion_coefficient"].get<double>(), j["csv"].get<std::string>().c_str());
  else
    std::printf("creep curve (%s): c11 = %.3f, no adhesion maximum up to creepage %.2f (F still rising) -> %s\n",
                condition.c_str(), j["kalker_c11"].get<double>(), j["adhesion_creepage"].get<double>(),
                j["csv"].get<std::string>().c_str());
}

void printStationary(const nlohmann::json& j) {
  std::printf("%s\n", j["model"].get<std::string>().c_str());
  const auto& adh = j["adhesion_limit"];
  if (adh["found"].get<bool>())
    std::printf("adhesion limit: creepage %.5f, %.1f N per wheel (%.0f N m at the wheelset)\n", adh["creepage"].get<double>(),
                adh["force_n"].get<double>(), adh["wheelset_torque_nm"].get<double>());
  else
    std::printf("no adhesion maximum up to creepage %.2f at this speed\n", adh["creepage"].get<double>());
  for (const auto& r : j["regimes"])
    std::printf("balanced regime: creepage %.6f [%s], torque %.1f N m, efficiency %.5f, residual %.2g N m\n",
                r["creepage"].get<double>(), r["branch"].get<std::string>().c_str(), r["wheelset_torque_nm"].get<double>(),
                r["efficiency"].get<double>(), r["torque_residual_nm"].get<double>());
  for (const auto& r : j["at_nominal_torque"])
    std::printf("nominal torque transmitted at creepage %.6f [%s]\n", r["creepage"].get<double>(),
                r["branch"].get<std::string>().c_str());
  std::printf("nominal-torque speed against mu_s (dry, wet) -> %s\n", j["nominal_torque_speed_csv"].get<std::string>().c_str());
}

void printStability(const nlohmann::json& j) {
  std::printf("%s\n", j["model"].get<std::string>().c_str());
  for (const auto& g : j["regimes"]) {
    std::printf("regime at creepage %.6f [%s]: %s\n", g["regime"]["creepage"].get<double>(),
                g["regime"]["branch"].get<std::string>().c_str(), g["stability"]["classification"].get<std::string>().c_str());
    for (const auto& md : g["stability"]["modes"]) {
      std::printf("  %-12s %9.3f Hz  damping ratio %+.5f  (%.4g %+.4gi 1/s)", md["kind"].get<std::string>().c_str(),
                  md["frequency_hz"].get<double>(), md["damping_ratio"].get<double>(), md["eigenvalue_re"].get<double>(),
                  md["eigenvalue_im"].get<double>());
      // The thesis's rebound frequency (k_y 20 MN/m per box, the reference guidance) and its rotor +
      // shaft frequency (the calibration target of k_a, undamped and creep-free).
      const std::string kind = md["kind"].get<std::string>();
      const double f = md["frequency_hz"].get<double>();
      const bool reference_guidance = !j.contains("case") || j["case"].value("guidance_stiffness_n_m", nlohmann::json()).is_null();
      if (kind == "rebound" && reference_guidance)
        std::printf("  thesis %.1f Hz (%+.1f %%)", published::kReboundHz, 100.0 * (f / published::kReboundHz - 1.0));
      if (kind == "rotor-shaft")
        std::printf("  thesis %.1f Hz (%+.1f %%; 22.50 Hz undamped and creep-free, by calibration)", published::kRotorShaftHz,
                    100.0 * (f / published::kRotorShaftHz - 1.0));
      std::printf("\n");
    }
  }
  std::printf("deviations from the thesis: README, \"Longitudinal drive (MODEL.md §5)\" (its reference results)\n");
}

void printFreeMotion(const nlohmann::json& j);

}  // namespace

AnalysisCommand driveCommand(AnalysisKind kind) {
  std::function<void(const nlohmann::json&)> print;
  switch (kind) {
    case AnalysisKind::kCreep: print = printCreep; break;
    case AnalysisKind::kStationary: print = printStationary; break;
    case AnalysisKind::kStability: print = printStability; break;
    case AnalysisKind::kFreeMotion: print = printFreeMotion; break;
    default: throw std::logic_error("driveCommand: not a drive command");
  }
  return AnalysisCommand{kind, OperatingPointKind::kSpeed, false, false, false, {}, std::move(print)};
}

int runCreep(const std::vector<std::string>& argv) { return runAnalysisCommand(driveCommand(AnalysisKind::kCreep), argv); }

int runStationary(const std::vector<std::string>& argv) {
  return runAnalysisCommand(driveCommand(AnalysisKind::kStationary), argv);
}

int runStability(const std::vector<std::string>& argv) {
  return runAnalysisCommand(driveCommand(AnalysisKind::kStability), argv);
}

namespace {

void printFreeMotion(const nlohmann::json& j) {
  const auto& r = j["regime"];
  const auto& cy = j["limit_cycle"];
  std::printf("free motion from the regime at creepage %.6f [%s], %s\n  %s: %s at %.2f Hz, twist %.4g rad, "
              "rebound %.4g m, traction %.4g N -> %s\n",
              r["creepage"].get<double>(), r["branch"].get<std::string>().c_str(), j["integrator"].get<std::string>().c_str(),
              cy["state"].get<std::string>().c_str(), cy["mode"].get<std::string>().c_str(), cy["frequency_hz"].get<double>(),
              cy["twist_amplitude_rad"].get<double>(), cy["rebound_amplitude_m"].get<double>(),
              cy["traction_amplitude_n"].get<double>(), j["csv"].get<std::string>().c_str());
}

}  // namespace

int runFreeMotion(const std::vector<std::string>& argv) {
  return runAnalysisCommand(driveCommand(AnalysisKind::kFreeMotion), argv);
}

void printHopf(const nlohmann::json& j) {
  std::printf("Hopf diagram, %s damping degree, regime at %.2f x the adhesion-limit creepage (%.2f km/h):\n",
              j["parameter"].get<std::string>().c_str(), j["creepage_ratio"].get<double>(), j["speed_m_s"].get<double>() * 3.6);
  for (const auto& p : j["points"]) {
    const auto& cy = p["limit_cycle"];
    std::printf("  %.4f: max Re %+.4f 1/s, %s (%s %.2f Hz, twist %.3g rad, rebound %.3g m)\n",
                p["damping_degree"].get<double>(), p["max_real_part_per_s"].get<double>(),
                cy["state"].get<std::string>().c_str(), cy["mode"].get<std::string>().c_str(),
                cy["frequency_hz"].get<double>(), cy["twist_amplitude_rad"].get<double>(),
                cy["rebound_amplitude_m"].get<double>());
  }
  const double point = j["hopf_point"].get<double>();
  if (point >= 0) {
    std::printf("%s point: %.4f", j["crossing"].get<std::string>().c_str(), point);
    printThesisHopf(point, j["parameter"].get<std::string>());
    std::printf(" -> %s\n", j["csv"].get<std::string>().c_str());
  } else {
    std::printf("no Hopf point in the range -> %s\n", j["csv"].get<std::string>().c_str());
  }
}

namespace {

// `hopf --method continuation`: the bifurcation analysis in the chosen damping degree over the
// --degrees range (from its largest value towards its smallest: from the stable side), on the
// sweep's regime (kappa x the adhesion-limit creepage, mu_s of the reference case unless given).
int runHopfContinuation(const Args& a, const AnalysisCase& c, const std::string& which) {
  for (const char* o : {"duration", "threads"})
    if (a.has(o))
      throw ValidationError(std::string("--") + o, a.text(o, ""), std::string("--") + o + " applies to --method sweep");
  // The sweep's own checks of --parameter, --degrees and the case's operating point.
  std::map<std::string, std::string> sweep;
  for (const char* o : {"parameter", "degrees"})
    if (a.has(o)) sweep[o] = a.text(o, "");
  optimiser::validateHopf(c, AnalysisOptions(sweep, "--"));
  std::vector<double> degrees;
  {
    std::stringstream list(a.text("degrees", optimiser::kDefaultHopfDegrees));
    for (std::string item; std::getline(list, item, ',');) degrees.push_back(parseNumber(item, "--degrees"));
  }
  if (degrees.size() < 2)
    throw ValidationError("--degrees", a.text("degrees", ""),
                          "--degrees has at least two values with --method continuation (the range continued over)");
  AnalysisCase regime = c;
  regime.operating_point = OperatingPointKind::kCreepageRatio;
  regime.creepage_ratio = c.creepage_ratio.value_or(2.0);  // the sweep's default kappa
  if (!c.static_friction) {
    const ParameterTable t = parameterTable(c);
    regime.static_friction = staticFrictionForNominalAdhesionLimit(caseDriveBase(c, t, caseWheelset(c, t)));
  }
  std::map<std::string, std::string> values = {{"parameter", which + "_damping_degree"},
                                               {"from", formatValue(degrees.back())},
                                               {"to", formatValue(degrees.front())}};
  for (const char* o : {"points", "perturbation"})
    if (a.has(o)) values[o] = a.text(o, "");
  const AnalysisOptions options(values, "--");
  AnalysisReport r;
  ProgressLine line("hopf");
  bool shown = false;
  const auto show = [&](const std::string& text, bool last) {
    line.update(text, /*force=*/last);
    shown = true;
  };
  if (a.has("server")) {
    r = RemoteClient::fromArgs(a).analyse(AnalysisKind::kBifurcation, regime, options, [&](const v1::JobEvent& e) {
      if (e.evaluations_total() > 0 && !e.message().empty()) show(e.message(), e.evaluations_done() >= e.evaluations_total());
    });
  } else {
    checkLocalBudget(estimateAnalysis(AnalysisKind::kBifurcation, regime, options), "this Hopf continuation");
    const ProgressScope progress([&](const Progress& p) { show(p.message, p.done >= p.total); });
    r = runAnalysis(AnalysisKind::kBifurcation, regime, options);
  }
  if (shown) line.finish();
  r.summary["method"] = "continuation";
  writeTables(a, r);
  if (a.flag("json")) {
    std::cout << r.summary.dump(2) << '\n';
    return 0;
  }
  printBifurcationReport(r.summary);
  const auto& hopf = r.summary["first_hopf"];
  if (hopf.is_object()) {
    const double point = hopf["parameter"].get<double>();
    std::printf("Hopf point: %.4f", point);
    printThesisHopf(point, which);
    std::printf("\n");
  } else {
    std::printf("no Hopf point in the range\n");
  }
  return 0;
}

}  // namespace

int runHopf(const std::vector<std::string>& argv) {
  auto opts = driveOptionNames();
  opts.insert({"parameter", "degrees", "duration", "perturbation", "threads", "method", "points"});
  for (const auto& o : remoteOptionNames()) opts.insert(o);
  const Args a(argv, opts, driveFlagNames());
  const std::string method = a.text("method", "sweep");
  if (method != "sweep" && method != "continuation")
    throw ValidationError("--method", "'" + method + "'", "--method is sweep or continuation");
  if (method == "sweep" && a.has("points"))
    throw ValidationError("--points", a.text("points", ""), "--points applies to --method continuation");
  const std::string which = a.text("parameter", "coupling");
  // The diagram sets the speed (for kappa) and the swept damping degree itself.
  for (const char* o : {"speed", "operating-point", which == "coupling" ? "coupling-damping" : "guidance-damping"})
    if (a.has(o)) throw ValidationError(std::string("--") + o, a.text(o, ""), "is set by the Hopf diagram itself");
  const AnalysisCase c = caseFromArgs(a, OperatingPointKind::kAdhesionLimit, /*forced_options=*/false);
  if (method == "continuation") return runHopfContinuation(a, c, which);
  std::map<std::string, std::string> values;
  for (const auto& o : optimiser::hopfOptionNames())
    if (a.has(o)) values[o] = a.text(o, "");
  const AnalysisOptions options(values, "--");
  // The points are independent: spread over the cores (--threads, default all), or the server's.
  if (!a.has("server")) checkLocalBudget(optimiser::estimateHopf(c, options, a.integer("threads", 0)), "this Hopf diagram");
  AnalysisReport r = a.has("server") ? RemoteClient::fromArgs(a).analyse(optimiser::kHopfAnalysis, c, options)
                                     : optimiser::hopfReport(c, options, a.integer("threads", 0));
  writeTables(a, r);
  if (a.flag("json")) std::cout << r.summary.dump(2) << '\n';
  else printHopf(r.summary);
  return 0;
}

}  // namespace wheelset::cli
