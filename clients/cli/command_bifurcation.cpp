// `wheelset bifurcation`: the bifurcation diagram of the drive by numerical continuation
// (case/bifurcation.hpp), and its text print: the equilibrium branch with its Hopf points and
// folds, each branch of limit cycles with its special points and why it ended, the
// two-parameter curves, the files written.
#include <cmath>
#include <cstdio>
#include <string>

#include "analysis_command.hpp"
#include "commands.hpp"

namespace wheelset::cli {

namespace {

double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

void printSpecial(const nlohmann::json& s, const std::string& p1) {
  const std::string kind = s["kind"].get<std::string>();
  if (kind == "Hopf") {
    std::printf("  Hopf %d at %s = %.6g: %.3f Hz, first Lyapunov coefficient %+.4g (%s)\n", s["number"].get<int>(),
                p1.c_str(), number(s, "parameter"), number(s, "frequency_hz"), number(s, "first_lyapunov"),
                s["criticality"].get<std::string>().c_str());
  } else if (kind == "fold") {
    std::printf("  fold of the regime at %s = %.6g\n", p1.c_str(), number(s, "parameter"));
  } else {
    const auto& a = s["amplitudes"];
    std::printf("  %s on cycle branch %d (%s) at %s = %.6g: period %.5g s (%.3f Hz), traction amplitude %.4g N, "
                "coupling %.4g N m\n",
                kind.c_str(), s["branch"].get<int>(), s["origin"].get<std::string>().c_str(), p1.c_str(),
                number(s, "parameter"), number(s, "period_s"), number(s, "frequency_hz"),
                number(a, "traction_force_amplitude_n"), number(a, "coupling_torque_amplitude_nm"));
  }
}

void printBifurcation(const nlohmann::json& j) {
  const std::string p1 = j["parameter"].get<std::string>();
  const auto& rq = j["request"];
  const auto& eq = j["equilibria"];
  std::printf("bifurcation diagram in %s from %.6g towards %.6g at %.2f km/h", p1.c_str(), number(rq, "from"),
              number(rq, "to"), number(j, "speed_kmh"));
  if (j["second"].is_string())
    std::printf(", second parameter %s in [%.6g, %.6g]", j["second"].get<std::string>().c_str(), number(rq, "second_from"),
                number(rq, "second_to"));
  std::printf("\nequilibria: %d points (end: %s), %d Hopf points, %d folds\n", eq["points"].get<int>(),
              eq["end"].get<std::string>().c_str(), eq["hopf_points"].get<int>(), eq["folds"].get<int>());
  for (const auto& s : j["special_points"])
    if (s["branch"].is_string()) printSpecial(s, p1);
  for (const auto& b : j["cycle_branches"]) {
    std::printf("cycle branch %d (%s): %d cycles (end: %s)", b["branch"].get<int>(), b["origin"].get<std::string>().c_str(),
                b["points"].get<int>(), b["end"].get<std::string>().c_str());
    if (b.contains("last"))
      std::printf(", last at %s = %.6g: period %.5g s, traction amplitude %.4g N, %s", p1.c_str(),
                  number(b["last"], "parameter"), number(b["last"], "period_s"),
                  number(b["last"]["amplitudes"], "traction_force_amplitude_n"),
                  b["last"]["stable"].get<bool>() ? "stable" : "unstable");
    std::printf("\n");
    for (const auto& s : j["special_points"])
      if (s["branch"].is_number() && s["branch"] == b["branch"]) printSpecial(s, p1);
  }
  if (j.contains("curves")) {
    for (const char* which : {"hopf", "fold_of_cycles"})
      for (const auto& c : j["curves"][which]) {
        std::printf("%s curve %d: %d points (end: %s)", std::string(which) == "hopf" ? "Hopf" : "fold-of-cycles",
                    c["curve"].get<int>(), c["points"].get<int>(), c["end"].get<std::string>().c_str());
        if (c.contains("second_min"))
          std::printf(", %s from %.6g to %.6g", j["second"].get<std::string>().c_str(), number(c, "second_min"),
                      number(c, "second_max"));
        std::printf("\n");
      }
  }
  std::printf("equilibria -> %s, cycles -> %s", j["equilibria_csv"].get<std::string>().c_str(),
              j["cycles_csv"].get<std::string>().c_str());
  if (j.contains("hopf_curve_csv"))
    std::printf(", Hopf curve -> %s, fold curve -> %s", j["hopf_curve_csv"].get<std::string>().c_str(),
                j["fold_curve_csv"].get<std::string>().c_str());
  std::printf("\n");
}

}  // namespace

AnalysisCommand bifurcationCommand() {
  return AnalysisCommand{AnalysisKind::kBifurcation, OperatingPointKind::kSpeed, false, false, false, {}, printBifurcation};
}

void printBifurcationReport(const nlohmann::json& summary) { printBifurcation(summary); }

int runBifurcation(const std::vector<std::string>& argv) { return runAnalysisCommand(bifurcationCommand(), argv); }

}  // namespace wheelset::cli
