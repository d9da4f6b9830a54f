// Our continuation library's zeta_a cycle branch at the reference descending regime (kappa 2, dry
// mu_s 0.29585) against AUTO-07p's (the CSV run_auto_drive.py writes for auto07p.drive_cycles):
//   the Hopf point (AUTO's HB row) within 1e-6 relative;
//   at each of AUTO's user points (UZ rows, round zeta_a values): our cycle corrected at exactly
//   that zeta_a (correctCycle from the nearest cycle of our branch; where Newton falls onto the
//   equilibrium instead, A^2 interpolated linearly in zeta_a between our neighbours, A ~
//   sqrt(zeta_H - zeta) near the Hopf point), its period and traction amplitude within 1e-4
//   relative of AUTO's, and the same stability.
// Usage: compare_drive_cycles AUTO_CSV. Prints the table; exit status 0 when all agree, 1 otherwise.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "auto_csv.hpp"
#include "auto_drive_case.hpp"
#include "wheelset/continuation/cycle_continuation.hpp"

namespace {

using namespace wheelset;
using namespace wheelset::continuation;

// AUTO's NTST 200 against 100 differs below 1e-5 (the auto07p.drive_cycles mesh check); ours is
// the RK4 shooting of ~400+ steps a period with amplitudes sampled at the steps (~3e-5 low).
constexpr double kAgainstAuto = 1e-4;
// Both locate the Hopf point to ~1e-10 on the same equations.
constexpr double kHopfAgainstAuto = 1e-6;

struct AutoRow {
  double zeta = 0, period_s = 0, traction_n = 0;
  std::string stable, type;
};

std::vector<AutoRow> readAuto(const std::string& path) {
  std::vector<AutoRow> rows;
  for (const auto& f : readAutoCsv(path)) {
    AutoRow r;
    r.zeta = std::stod(f.at("zeta_a"));
    r.period_s = std::stod(f.at("period_s"));
    r.traction_n = std::stod(f.at("traction_amplitude_n"));
    r.stable = f.at("stable");
    r.type = f.at("auto_type");
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s AUTO_CSV\n", argv[0]);
    return 2;
  }
  const std::vector<AutoRow> autos = readAuto(argv[1]);
  const AnalysisCase c = dryDescendingCase(2.0);
  const BifurcationRequest r = oneCycleBranch("coupling_damping_degree", 0.1, 0.0, 200, 0.02);
  const BifurcationDiagram d = bifurcationDiagram(c, r);
  if (d.cycle_branches.empty()) {
    std::printf("FAIL: no cycle branch\n");
    return 1;
  }
  const EquilibriumPoint& hopf = d.equilibria.points[static_cast<std::size_t>(d.cycle_branches.front().hopf_index)];
  const std::vector<Cycle>& cycles = d.cycle_branches.front().branch.cycles;
  const DriveSystem sys(caseDriveFamily(c, r.parameter), r.parameter);
  int failures = 0;
  for (const AutoRow& a : autos) {
    if (a.type != "HB") continue;
    failures += !reportAgainstAuto("Hopf point zeta_a", hopf.parameters.primary, a.zeta, kHopfAgainstAuto, "%.12g");
  }
  std::printf("%12s %16s %16s %9s %14s %14s %9s %6s %s\n", "zeta_a", "period ours", "period AUTO", "rel", "traction ours",
              "traction AUTO", "rel", "stable", "how");
  int compared = 0;
  for (const AutoRow& a : autos) {
    if (a.type != "UZ") continue;
    // Our neighbours on the branch (its zeta_a decreases from the Hopf point).
    std::size_t k = 1;
    while (k + 1 < cycles.size() && cycles[k].parameters.primary > a.zeta) ++k;
    const Cycle& below = cycles[k];
    const Cycle& above = cycles[k - 1];
    const Cycle& nearest =
        std::abs(below.parameters.primary - a.zeta) < std::abs(above.parameters.primary - a.zeta) ? below : above;
    double period = 0, traction = 0;
    bool stable = false;
    const char* how = "corrected";
    bool corrected = false;
    try {
      const Cycle x = correctCycle(sys, nearest.segment_starts.front(), nearest.period_s, Parameters{a.zeta, 0.0});
      const double amp = x.output_amplitudes[DriveSystem::kTractionForce];
      if (amp > 0.5 * std::min(below.output_amplitudes[0], above.output_amplitudes[0])) {
        period = x.period_s;
        traction = amp;
        stable = x.stable();
        corrected = true;
      }
    } catch (const std::exception&) {
    }
    if (!corrected) {
      how = "interpolated";
      const double w = (a.zeta - above.parameters.primary) / (below.parameters.primary - above.parameters.primary);
      const double a2 = (1 - w) * std::pow(above.output_amplitudes[0], 2) + w * std::pow(below.output_amplitudes[0], 2);
      traction = std::sqrt(a2);
      period = (1 - w) * above.period_s + w * below.period_s;
      stable = above.stable() && below.stable();
    }
    const double rp = period / a.period_s - 1, ra = traction / a.traction_n - 1;
    const bool same_stability = a.stable.empty() || (a.stable == "1") == stable;
    const bool ok = std::abs(rp) <= kAgainstAuto && std::abs(ra) <= kAgainstAuto && same_stability;
    std::printf("%12.6g %16.10g %16.10g %9.2e %14.8g %14.8g %9.2e %6s %s%s\n", a.zeta, period, a.period_s, rp, traction,
                a.traction_n, ra, stable ? "yes" : "no", how, ok ? "" : "  FAIL");
    failures += !ok;
    ++compared;
  }
  if (compared < 10) {
    std::printf("FAIL: only %d of AUTO's user points compared\n", compared);
    ++failures;
  }
  std::printf("%s: %d user points, %d failures (bound %g relative; Hopf %g)\n", failures ? "FAIL" : "PASS", compared,
              failures, kAgainstAuto, kHopfAgainstAuto);
  return failures ? 1 : 0;
}
