// wheelset: command-line front end of the wheelset–track solver.
//   wheelset params      [--params FILE] [--json]
//   wheelset modes       [--wear new|half-worn|worn] [--crown-position M] [--modes N] [--axle-boxes] [--json]
//   wheelset receptance  [--model torsion|bending] [--method modal|exact] [--fmin HZ] [--fmax HZ]
//                        [--points N] [--modes N] [--loss-factor ETA] [--out FILE.csv] [--json]
//   wheelset track       [--pads elastic|rigid|both] [--damping hysteretic|viscous] [--out-dir DIR]
//   wheelset frf         [--pads ...] [--damping ...] [--undamped] [--fmin] [--fmax] [--points] [--out-dir DIR]
//   wheelset spectra     [--pads ...] [--speed M/S] [--roughness FILE] [--roughness-column NAME] [--df HZ]
//                        [--fmax HZ] [--seed N] [--equal-phases] [--out-dir DIR]
//   wheelset forces      (spectra options) [--duration S] [--sample-rate HZ]
//   wheelset creep|stationary|stability|free-motion|hopf  [--condition dry|wet] [--mu-s MU] [--speed M/S |
//                        --creepage-ratio K] [--coupling-damping Z] [--guidance-damping Z]
//                        [--guidance-stiffness N/M] [--undamped] [--duration S] [--parameter coupling|guidance]
//                        [--degrees LIST]
//   wheelset forced      [--pads ...] [--condition] [--mu-s] [--method time|linear|both] [--duration S]
//                        [--seed N] [--df HZ]
//   wheelset motor       [case options] [--supply-frequency LIST] [--points N] [--out-dir DIR]
//   wheelset campbell    [case options] [--speeds V1:V2:N] [--out-dir DIR]
//   wheelset start-up    [case options] [--from-speed V] [--to-speed V] [--max-duration S] [--output-rate HZ]
//                        [--burst-threshold N] [--anti-slip on|off] [--harmonics on|off] [--rough-rails on|off]
//   wheelset bifurcation --parameter NAME --from LO --to HI [--second NAME --second-range LO:HI]
//                        [--perturbation P] [--points N] [--segments M] [--steps-per-period N] [case options]
//   wheelset calibrate   [--out-dir DIR] [--stage 1|all] [--threads N] [--json]
// Exit codes: 0 success, 2 invalid input (message names the field and the rule; also a case
// outside the model's domain), 3 a server job failed or was cancelled, 4 the server is
// unavailable (--server), 1 the model could not solve the case (a numerical failure) or an
// internal error.
// optimise and pareto (Ipopt) run in the helper program wheelset-optimise (design_forward.cpp):
// no executable links both Ipopt and Ceres (README Licence); this one keeps Ceres.

#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "wheelset/case/version.hpp"
#include "wheelset/optimiser/library_versions.hpp"
#include "library_versions.hpp"
#include "command_runner.hpp"
#include "commands.hpp"
#include "command_help.hpp"
#include "wheelset/numerics/allocator_tuning.hpp"

namespace {

const char* kUsage =
    "usage: wheelset <command> [options]\n"
    "commands:\n"
    "  params      print the parameter set with units and provenance\n"
    "  modes       torsion and bending natural frequencies of the wheelset\n"
    "  receptance  receptance table (CSV) of the torsion or bending model\n"
    "  track       rail point receptance (CSV) and characteristic frequencies of the pad presets\n"
    "  frf         vertical wheelset-bogie-track FRFs per unit roughness (CSV), characteristic frequencies\n"
    "  spectra     response spectra and RMS for a rail roughness at a running speed (CSV)\n"
    "  forces      contact-force time series Q1(t), Q2(t) synthesised from the spectra (CSV)\n"
    "  creep       Polach creep curve F(s), F(w) (CSV) and the adhesion limit\n"
    "  stationary  stationary regimes of the drive, adhesion limit, nominal-torque speed against mu_s\n"
    "  stability   eigenvalues of the linearised drive: frequencies, damping ratios, classification\n"
    "  free-motion nonlinear free motion from a perturbed regime, limit-cycle detection (CSV)\n"
    "  hopf        Hopf diagram: limit-cycle amplitude against the coupling or guidance damping degree\n"
    "  forced      forced response at an operating point to the rough-track contact forces\n"
    "  motor       torque-speed family of the converter-fed motor over supply frequencies (CSV)\n"
    "  campbell    Campbell diagram: drive modes against the converter's 6 f1, 12 f1, critical speeds (CSV)\n"
    "  start-up    start-up of the train on the converter at the adhesion limit, anti-slip control (CSV)\n"
    "  bifurcation bifurcation diagram by continuation: regime, Hopf points, limit cycles and their folds (CSV)\n"
    "  optimise    design optimisation: guidance stiffness, coupling damping, crown position (Ipopt)\n"
    "  pareto      trade-off of two outputs: the Pareto front of the design problem (Ipopt, CSV + JSON)\n"
    "  study       design study: grid or Latin hypercube over case fields, any outputs (parallel)\n"
    "  identify    fit parameters to measurement files (receptances, frequencies, axle-box RMS; Ceres)\n"
    "  calibrate   fit the reference set's estimates to the thesis's published figures (lema_calibrated.csv)\n"
    "  compare     every named output of two or more cases side by side, with the differences\n"
    "  job         jobs on a server: start KIND [options] | watch ID | get ID | rerun ID | list | cancel ID | delete ID\n"
    "              (--server HOST:PORT)\n"
    "  outputs     every named output with its unit, meaning and what it costs to compute\n"
    "  server-info a server's version, model, libraries and work budgets beside this client's (--server)\n"
    "common options: --params FILE (default: embedded reference set), --wear new|half-worn|worn,\n"
    "                --crown-position M (from the end next to wheel 1), --json\n"
    "wheelset --version: the version, git revision, model version and libraries of this program\n";

}  // namespace

int main(int argc, char** argv) {
  wheelset::tuneAllocatorForLargeResults();  // large results reuse their pages (allocator_tuning.hpp)
  using Command = int (*)(const std::vector<std::string>&);
  const std::map<std::string, Command> commands = {
      {"params", wheelset::cli::runParams},
      {"modes", wheelset::cli::runModes},
      {"receptance", wheelset::cli::runReceptance},
      {"track", wheelset::cli::runTrack},
      {"frf", wheelset::cli::runFrf},
      {"spectra", wheelset::cli::runSpectra},
      {"forces", wheelset::cli::runForces},
      {"creep", wheelset::cli::runCreep},
      {"stationary", wheelset::cli::runStationary},
      {"stability", wheelset::cli::runStability},
      {"free-motion", wheelset::cli::runFreeMotion},
      {"hopf", wheelset::cli::runHopf},
      {"forced", wheelset::cli::runForced},
      {"motor", wheelset::cli::runMotor},
      {"campbell", wheelset::cli::runCampbell},
      {"start-up", wheelset::cli::runStartUp},
      {"bifurcation", wheelset::cli::runBifurcation},
      {"optimise", wheelset::cli::runOptimise},
      {"study", wheelset::cli::runStudy},
      {"pareto", wheelset::cli::runPareto},
      {"identify", wheelset::cli::runIdentify},
      {"calibrate", wheelset::cli::runCalibrate},
      {"job", wheelset::cli::runJob},
      {"compare", wheelset::cli::runCompare},
      {"outputs", wheelset::cli::runOutputs},
      {"server-info", wheelset::cli::runServerInfo},
  };
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << wheelset::versionText("wheelset", {wheelset::proto::protobufLibrary(), wheelset::proto::grpcLibrary(),
                                                    wheelset::optimiser::ceresLibrary()});
    return 0;
  }
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "help") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::cerr << "error: unknown command '" << argv[1] << "'\n" << kUsage;
    return 2;
  }
  const std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& x : args)
    if (x == "--help" || x == "-h") {
      std::cout << wheelset::cli::commandHelp(it->first);
      return 0;
    }
  return wheelset::cli::runCommand(it->second, args);
}
