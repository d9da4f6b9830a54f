#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "analysis_command.hpp"
#include "drive_common.hpp"
#include "wheelset/optimiser/hopf_study.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

std::ofstream openCsv(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw ValidationError("--out-dir", "'" + path + "'", "output file is writable");
  f.precision(10);
  return f;
}

std::vector<double> parseList(const std::string& text, const std::string& field) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      throw ValidationError(field, "'" + item + "'", field + " is a comma-separated list of numbers");
    requireFinite(field, v);
    out.push_back(v);
  }
  require(!out.empty(), field, 0.0, field + " has at least one value");
  return out;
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
    for (const auto& md : g["stability"]["modes"])
      std::printf("  %-12s %9.3f Hz  damping ratio %+.5f  (%.4g %+.4gi 1/s)\n", md["kind"].get<std::string>().c_str(),
                  md["frequency_hz"].get<double>(), md["damping_ratio"].get<double>(), md["eigenvalue_re"].get<double>(),
                  md["eigenvalue_im"].get<double>());
  }
}

AnalysisCommand driveCommand(AnalysisKind kind, std::function<void(const nlohmann::json&)> print) {
  return AnalysisCommand{kind, OperatingPointKind::kSpeed, false, false, false, {}, std::move(print)};
}

}  // namespace

int runCreep(const std::vector<std::string>& argv) { return runAnalysisCommand(driveCommand(AnalysisKind::kCreep, printCreep), argv); }

int runStationary(const std::vector<std::string>& argv) {
  return runAnalysisCommand(driveCommand(AnalysisKind::kStationary, printStationary), argv);
}

int runStability(const std::vector<std::string>& argv) {
  return runAnalysisCommand(driveCommand(AnalysisKind::kStability, printStability), argv);
}

namespace {

nlohmann::json cycleJson(const LimitCycle& c) {
  return {{"state", c.state},
          {"mode", c.mode},
          {"frequency_hz", c.frequency_hz},
          {"rebound_amplitude_m", c.rebound_amplitude_m},
          {"twist_amplitude_rad", c.twist_amplitude_rad},
          {"traction_amplitude_n", c.traction_amplitude_n},
          {"growth_rate_per_s", c.growth_rate_per_s}};
}

FreeMotionOptions freeMotionOptions(const Args& a) {
  FreeMotionOptions o;
  o.duration_s = a.number("duration", o.duration_s);
  o.perturbation = a.number("perturbation", o.perturbation);
  return o;
}

}  // namespace

int runFreeMotion(const std::vector<std::string>& argv) {
  auto opts = driveOptionNames();
  opts.insert({"duration", "perturbation"});
  const Args a(argv, opts, driveFlagNames());
  const DriveSetup setup = driveSetup(a);
  const DriveModel& m = setup.point.model;
  const StationaryRegime& r = setup.point.regime;
  const FreeMotionResult f = freeMotion(m, r, freeMotionOptions(a));
  const std::string path = outputFile(a, "free_motion.csv");
  std::ofstream csv = openCsv(path);
  csv << "# " << f.integrator << "\ntime_s,rebound_m,wheel_twist_rad,traction_force_n\n";
  for (std::size_t k = 0; k < f.time_s.size(); ++k)
    csv << f.time_s[k] << ',' << f.rebound_m[k] << ',' << f.twist_rad[k] << ',' << f.traction_n[k] << '\n';
  const nlohmann::json j = {{"case", setup.analysis_case.toJson()}, {"model", m.description()}, {"regime", regimeJson(r)}, {"integrator", f.integrator},
                            {"steps_accepted", f.stats.accepted}, {"steps_rejected", f.stats.rejected},
                            {"limit_cycle", cycleJson(f.cycle)}, {"csv", path}};
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::printf("free motion from the regime at creepage %.6f [%s], %s\n  %s: %s at %.2f Hz, twist %.4g rad, "
              "rebound %.4g m, traction %.4g N -> %s\n",
              r.creepage, r.branch(), f.integrator.c_str(), f.cycle.state.c_str(),
              f.cycle.mode.c_str(), f.cycle.frequency_hz, f.cycle.twist_amplitude_rad, f.cycle.rebound_amplitude_m,
              f.cycle.traction_amplitude_n, path.c_str());
  return 0;
}

int runHopf(const std::vector<std::string>& argv) {
  auto opts = driveOptionNames();
  opts.insert({"parameter", "degrees", "duration", "perturbation", "threads"});
  const Args a(argv, opts, driveFlagNames());
  const std::string which = a.text("parameter", "coupling");
  if (which != "coupling" && which != "guidance")
    throw ValidationError("--parameter", "'" + which + "'", "--parameter is coupling or guidance");
  const std::vector<double> degrees = parseList(a.text("degrees", "0,0.005,0.01,0.015,0.02,0.03,0.05"), "--degrees");
  const double kappa = a.number("creepage-ratio", 2.0);
  // The diagram sets the speed (for kappa) and the swept damping degree itself.
  for (const char* o : {"speed", "operating-point", which == "coupling" ? "coupling-damping" : "guidance-damping"})
    if (a.has(o)) throw ValidationError(std::string("--") + o, a.text(o, ""), "is set by the Hopf diagram itself");
  // The diagram finds its own speed for kappa: the case supplies the drive, not the point.
  const AnalysisCase c = caseFromArgs(a, OperatingPointKind::kAdhesionLimit, /*forced_options=*/false);
  const ParameterTable t = parameterTable(c);
  DriveModel base = caseDriveBase(c, t, caseWheelset(c, t));
  // Default static friction: the reference case's, whose adhesion limit carries the nominal torque.
  if (!a.has("mu-s")) base = base.withStaticFriction(staticFrictionForNominalAdhesionLimit(base));
  // The points are independent: spread over the cores (--threads, default all).
  const HopfDiagram h = optimiser::hopfDiagramParallel(
      base, which == "coupling" ? HopfParameter::kCoupling : HopfParameter::kGuidance, degrees, kappa,
      freeMotionOptions(a), a.integer("threads", 0));
  const std::string path = outputFile(a, "hopf_" + which + ".csv");
  std::ofstream csv = openCsv(path);
  csv << "damping_degree,max_real_part_per_s,state,mode,frequency_hz,twist_amplitude_rad,rebound_amplitude_m,"
         "traction_amplitude_n\n";
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : h.points) {
    csv << p.damping_degree << ',' << p.max_real_part << ',' << p.cycle.state << ',' << p.cycle.mode << ','
        << p.cycle.frequency_hz << ',' << p.cycle.twist_amplitude_rad << ',' << p.cycle.rebound_amplitude_m << ','
        << p.cycle.traction_amplitude_n << '\n';
    points.push_back({{"damping_degree", p.damping_degree}, {"max_real_part_per_s", p.max_real_part},
                      {"limit_cycle", cycleJson(p.cycle)}});
  }
  const nlohmann::json j = {{"case", c.toJson()}, {"parameter", which}, {"creepage_ratio", kappa}, {"speed_m_s", h.speed_m_s},
                            {"hopf_point", h.hopf_point}, {"crossing", h.crossing}, {"points", points}, {"csv", path}};
  if (a.flag("json")) {
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::printf("Hopf diagram, %s damping degree, regime at %.2f x the adhesion-limit creepage (%.2f km/h):\n",
              which.c_str(), kappa, h.speed_m_s * 3.6);
  for (const auto& p : h.points)
    std::printf("  %.4f: max Re %+.4f 1/s, %s (%s %.2f Hz, twist %.3g rad, rebound %.3g m)\n", p.damping_degree,
                p.max_real_part, p.cycle.state.c_str(), p.cycle.mode.c_str(), p.cycle.frequency_hz,
                p.cycle.twist_amplitude_rad, p.cycle.rebound_amplitude_m);
  if (h.hopf_point >= 0)
    std::printf("%s point: %.4f (published Hopf point, coupling: 0.01) -> %s\n", h.crossing.c_str(), h.hopf_point, path.c_str());
  else std::printf("no Hopf point in the range -> %s\n", path.c_str());
  return 0;
}

}  // namespace wheelset::cli
