// Our continuation library's fold of cycles against AUTO-07p's (the CSV run_auto_drive.py writes
// for auto07p.cycle_fold): the damped reference drive at kappa 5 (dry, mu_s of the nominal
// adhesion limit), continued in the guidance damping degree zeta_y from 0.05 down. Its Hopf
// point is subcritical; the unstable cycles born there run up in zeta_y and fold back into stable
// ones. Checked:
//   the Hopf point (AUTO's HB row) within 1e-6 relative;
//   the fold of cycles (our cycle branch's special point with CycleEvent::kFold, AUTO's LP row):
//   its zeta_y, period and traction amplitude within 1e-4 relative.
// Usage: compare_cycle_fold AUTO_CSV [STEPS_PER_PERIOD] (0 or none: our RK4 steps chosen
// automatically; more to see our discretisation error). Exit status 0 when all agree.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "auto_csv.hpp"
#include "auto_drive_case.hpp"
#include "wheelset/continuation/cycle_continuation.hpp"

namespace {

using namespace wheelset;
using namespace wheelset::continuation;

// AUTO's NTST 100 against 200 agrees at the fold to ~1e-8 (the auto07p.cycle_fold mesh check);
// ours is RK4 shooting (1348 steps a period here) with the amplitude sampled at the steps (~2e-6
// low; 7e-8 at twice the steps), the fold's zeta_y and period ~1e-10 off.
constexpr double kAgainstAuto = 1e-4;
// Both locate the Hopf point to ~1e-10 on the same equations (AUTO with EPSS 1e-10: at its
// default 1e-8 its HB lies 1.3e-7 off).
constexpr double kHopfAgainstAuto = 1e-6;

struct AutoRow {
  double zeta = 0, period_s = 0, traction_n = 0;
  std::string label;
};

std::vector<AutoRow> readAuto(const std::string& path) {
  std::vector<AutoRow> rows;
  for (const auto& f : readAutoCsv(path)) {
    AutoRow r;
    r.zeta = std::stod(f.at("zeta_y"));
    r.period_s = std::stod(f.at("period_s"));
    r.traction_n = std::stod(f.at("traction_amplitude_n"));
    r.label = f.at("label");
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s AUTO_CSV [STEPS_PER_PERIOD]\n", argv[0]);
    return 2;
  }
  const std::vector<AutoRow> autos = readAuto(argv[1]);
  const AutoRow* auto_hopf = nullptr;
  const AutoRow* auto_fold = nullptr;
  for (const AutoRow& a : autos) {
    if (a.label == "HB" && !auto_hopf) auto_hopf = &a;
    if (a.label == "LP" && !auto_fold) auto_fold = &a;
  }
  if (!auto_hopf || !auto_fold) {
    std::printf("FAIL: AUTO's CSV has no %s row\n", auto_hopf ? "LP" : "HB");
    return 1;
  }
  const AnalysisCase c = dryDescendingCase(5.0);
  BifurcationRequest r = oneCycleBranch("guidance_damping_degree", 0.05, 0.0, 150, 0.5);
  if (argc == 3) r.shooting.steps_per_period = std::atoi(argv[2]);
  const BifurcationDiagram d = bifurcationDiagram(c, r);
  if (d.cycle_branches.empty()) {
    std::printf("FAIL: no cycle branch\n");
    return 1;
  }
  const EquilibriumPoint& hopf = d.equilibria.points[static_cast<std::size_t>(d.cycle_branches.front().hopf_index)];
  const CycleBranch& b = d.cycle_branches.front().branch;
  const Cycle* fold = nullptr;
  for (std::size_t k : b.special)
    if (b.cycles[k].event == CycleEvent::kFold && !fold) fold = &b.cycles[k];
  std::printf("static friction %.10g, %zu cycles, l1 %.4g\n", *c.static_friction, b.cycles.size(), hopf.first_lyapunov);
  if (!fold) {
    std::printf("FAIL: no fold of cycles on our branch\n");
    return 1;
  }
  std::printf("our RK4 steps per period %d\n", fold->steps_per_period);
  int failures = 0;
  failures += !reportAgainstAuto("Hopf zeta_y", hopf.parameters.primary, auto_hopf->zeta, kHopfAgainstAuto, "%.12g");
  failures += !reportAgainstAuto("fold zeta_y", fold->parameters.primary, auto_fold->zeta, kAgainstAuto, "%.12g");
  failures += !reportAgainstAuto("fold period (s)", fold->period_s, auto_fold->period_s, kAgainstAuto, "%.12g");
  failures += !reportAgainstAuto("fold traction ampl. (N)", fold->output_amplitudes[DriveSystem::kTractionForce],
                      auto_fold->traction_n, kAgainstAuto, "%.10g");
  if (!(hopf.first_lyapunov > 0)) {
    std::printf("FAIL: the Hopf point is not subcritical\n");
    ++failures;
  }
  if (!(fold->parameters.primary > hopf.parameters.primary)) {
    std::printf("FAIL: the fold is not above the Hopf point\n");
    ++failures;
  }
  std::printf("%s: %d failures (bound %g relative; Hopf %g)\n", failures ? "FAIL" : "PASS", failures, kAgainstAuto,
              kHopfAgainstAuto);
  return failures ? 1 : 0;
}
