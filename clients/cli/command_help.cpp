#include "command_help.hpp"

#include <map>
#include <set>

#include "commands.hpp"

namespace wheelset::cli {

namespace {

const char* kCaseOptions =
    "case options (drive commands, forced, optimise, study):\n"
    "  --case FILE            an analysis case as JSON (the \"case\" of any result); options override it\n"
    "  --params FILE          parameter file (every key; default: the embedded reference set)\n"
    "  --set KEY=V[,KEY=V]    override parameter-file keys or numeric case fields\n"
    "  --wear new|half-worn|worn   --crown-position M   --condition dry|wet   --mu-s MU\n"
    "  --operating-point adhesion-limit|nominal-torque|creepage-ratio|speed\n"
    "  --speed M/S | --creepage-ratio K   (each implies its operating point)\n"
    "  --coupling-damping Z  --guidance-damping Z  --guidance-stiffness N/M  --undamped\n"
    "  --motor kloss|circuit  --stator-resistance-ratio R\n";
const char* kServerOptions =
    "server (every command: params, modes, receptance, track, frf, spectra, forces, creep, stationary,\n"
    "stability, free-motion, hopf, forced, optimise, study, identify, calibrate):\n"
    "  --server HOST:PORT     run on wheelset-server; the same JSON and CSV as the local run\n"
    "  --token T              its shared token (default $WHEELSET_SERVER_TOKEN)\n"
    "  exit codes: 0 ok, 2 invalid input, 3 job failed or cancelled, 4 server unavailable\n";
const char* kExcitationOptions =
    "excitation and time-domain options (forced, optimise, study):\n"
    "  --pads rigid|elastic   --damping hysteretic|viscous   --modes N\n"
    "  --roughness FILE  --roughness-column NAME  --roughness-offset DB  --seed N  --equal-phases\n"
    "  --df HZ  --fmax HZ  --duration S  --transient S  --time-step S\n";

}  // namespace

std::string commandHelp(const std::string& command) {
  if (command == "compare") return compareUsage();
  static const std::map<std::string, std::string> kHelp = {
      {"params", std::string("wheelset params [case options] [--json]\n"
                             "  the parameter set the case resolves to (--params FILE, or the embedded reference set, with\n"
                             "  --set overrides), with units and provenance\n") + kCaseOptions},
      {"modes", "wheelset modes [--wear W] [--crown-position M] [--modes N] [--axle-boxes] [--json]\n"
                "  exact torsion and bending natural frequencies\n"},
      {"receptance", "wheelset receptance [--model torsion|bending] [--method modal|exact] [--fmin HZ] [--fmax HZ]\n"
                     "  [--points N] [--modes N] [--loss-factor ETA] [--out FILE.csv] [--json]\n"},
      {"track", "wheelset track [--pads rigid|elastic|both] [--damping hysteretic|viscous] [--out-dir DIR] [--json]\n"},
      {"frf", "wheelset frf [--pads ...] [--damping ...] [--undamped] [--fmin] [--fmax] [--points] [--out-dir DIR]\n"},
      {"spectra", "wheelset spectra [--pads ...] [--speed M/S] [--roughness FILE] [--roughness-column NAME]\n"
                  "  [--df HZ] [--fmax HZ] [--seed N] [--equal-phases] [--out-dir DIR] [--json]\n"},
      {"forces", "wheelset forces (spectra options) [--duration S] [--sample-rate HZ]\n"
                 "  contact-force series Q1(t), Q2(t); loss of contact (Q <= 0) is reported\n"},
      {"creep", std::string("wheelset creep [case options] [--json]\n  Polach creep curve and adhesion limit\n") + kCaseOptions},
      {"stationary", std::string("wheelset stationary [case options] [--json]\n") + kCaseOptions},
      {"stability", std::string("wheelset stability [case options] [--json]\n") + kCaseOptions},
      {"free-motion", std::string("wheelset free-motion [case options] [--duration S] [--perturbation P] [--json]\n") +
                          kCaseOptions},
      {"hopf", std::string("wheelset hopf [case options] [--parameter coupling|guidance] [--degrees LIST]\n"
                           "  [--creepage-ratio K (default 2)] [--duration S] [--threads N] [--json]\n") + kCaseOptions},
      {"forced", std::string("wheelset forced [case options] [excitation options] [--method time|linear|both]\n"
                             "  [--history S] [--out-dir DIR] [--json]   (default: the adhesion-limit reference case, both pads)\n"
                             "  --history S: seconds of the record written as time histories (drive_history_<pads>.csv,\n"
                             "  default 2; 0: none)\n") +
                     kCaseOptions + kExcitationOptions},
      {"optimise", std::string("wheelset optimise [case options] [--variable NAME=LO:HI ...] [--objective OUTPUT]\n"
                               "  [--scenario FIELD=V;FIELD=V ...] [--aggregate mean|worst] [--constraint OUTPUT<=V ...]\n"
                               "  [--starts N] [--seed-starts N] [--threads N] [--max-iterations N] [--tolerance REL] [--no-time-check] [--out FILE.json] [--json]\n"
                               "  default: k_y in [5, 60] MN/m, zeta_a in [0.01, 0.5], b in [l/4, l/2] at the\n"
                               "  adhesion-limit reference case with elastic pads; objective traction_force_rms_n\n") +
                       kCaseOptions + kExcitationOptions},
      {"job", std::string("wheelset job start KIND [KIND's options] --server HOST:PORT [--json]   (prints the job id)\n"
                          "wheelset job watch ID --server HOST:PORT [--out-dir DIR] [--json]  (live progress, then the result)\n"
                          "wheelset job get ID | cancel ID | delete ID --server HOST:PORT [--json]\n"
                          "  (get: a result of any size, streamed; delete: a finished job with its events and result)\n"
                          "wheelset job list --server HOST:PORT [--state queued|running|succeeded|failed|cancelled|interrupted] [--json]\n"
                          "  KIND: optimise, study, hopf, forced and the analysis commands (one job per command: give --pads\n"
                          "  for forced). watch exits 3 when the job failed or was cancelled.\n") + kServerOptions},
      {"study", std::string("wheelset study [case options] --variable NAME=LO:HI[:LEVELS] ... [--outputs A,B,...]\n"
                            "  [--design grid|lhs] [--samples N] [--seed-samples N] [--threads N] [--out-dir DIR] [--json]\n") +
                    kCaseOptions + kExcitationOptions},
  };
  if (command == "identify") return identifyUsage() + kCaseOptions;
  if (command == "calibrate") return calibrateUsage();
  if (command == "outputs") return outputsUsage();
  const auto it = kHelp.find(command);
  if (it == kHelp.end()) return "no help for " + command + "\n";
  static const std::set<std::string> kOnServer = {"modes", "receptance", "track", "frf", "spectra", "forces", "creep",
                                                  "stationary", "stability", "hopf", "forced", "optimise", "study"};
  return kOnServer.count(command) ? it->second + kServerOptions : it->second;
}

}  // namespace wheelset::cli
