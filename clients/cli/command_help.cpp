#include "command_help.hpp"

#include <map>
#include <set>

#include "commands.hpp"
#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/case_evaluation.hpp"

namespace wheelset::cli {

namespace {

// Every command's help: what it computes and writes, its own options with defaults and units,
// the shared option blocks it accepts, its exit codes and an example. e2e.cli_help checks that
// each help names every option its command's parser accepts.

const char* kCaseOptions =
    "case options (the analysis case; every result's JSON \"case\" can be given back with --case):\n"
    "  --case FILE            an analysis case as JSON; the options below override its fields\n"
    "  --params FILE          parameter file, every key (default: the embedded reference set; see\n"
    "                         `wheelset params`)\n"
    "  --set KEY=V[,KEY=V]    override parameter-file keys (SI value in the key's unit) or numeric case\n"
    "                         fields (default: none)\n"
    "  --wear new|half-worn|worn   wheel wear state (default new)\n"
    "  --crown-position M     gear crown position b from the end next to wheel 1, m (default: the set's\n"
    "                         axle.crown_position, 0.708 m in the reference set)\n"
    "  --condition dry|wet    rail condition (default dry)\n"
    "  --mu-s MU              static friction coefficient mu_s, 1 (default: the set's mu_0 for the rail\n"
    "                         condition; adhesion-limit: the mu_s whose limit carries exactly the nominal\n"
    "                         torque, 0.2958 dry; nominal-torque: 0.55)\n"
    "  --operating-point adhesion-limit|nominal-torque|creepage-ratio|speed   where the drive works\n"
    "                         (default: this command's, below)\n"
    "  --speed M/S            running speed, m/s; implies operating point speed (default: the set's\n"
    "                         nominal speed V_n, 19.83 m/s = 71.4 km/h)\n"
    "  --creepage-ratio K     the speed where the motor balances K x the adhesion-limit creepage, 1;\n"
    "                         implies operating point creepage-ratio (> 1: descending branch)\n"
    "  --coupling-damping Z   coupling damping degree zeta_a, 1 (default: the set's, 0.1)\n"
    "  --guidance-damping Z   guidance damping degree zeta_y, 1 (default: the set's, 0.1)\n"
    "  --guidance-stiffness N/M   guidance stiffness k_y per axle box, N/m (default: the set's, 20e6)\n"
    "  --motor kloss|circuit  motor model (default kloss)\n"
    "  --stator-resistance-ratio R   circuit motor R1 / X, 1 (default 0)\n"
    "  --undamped             no coupling, guidance or torsion modal damping (vertical commands: no\n"
    "                         track, suspension or modal damping)\n"
    "output options:\n"
    "  --out-dir DIR          directory of the CSV and other files written (default .; created)\n"
    "  --json                 print the result as one JSON document on stdout\n";

const char* kExcitationOptions =
    "excitation, vertical-model and time-domain options:\n"
    "  --pads rigid|elastic   rail pad preset (default: this command's, below)\n"
    "  --damping hysteretic|viscous   track damping model (default hysteretic)\n"
    "  --modes N              elastic wheelset modes in the vertical model (default 2)\n"
    "  --roughness FILE       rail roughness table (default: the embedded table)\n"
    "  --roughness-column NAME   its column of levels (default CNOSSOS_M_dB)\n"
    "  --roughness-offset DB  added to every roughness level, dB (default 0)\n"
    "  --seed N               seed of the rail phases, integer >= 0 (default 1)\n"
    "  --equal-phases         the same phases on both rails (default: independent)\n"
    "  --df HZ                line spacing of the load lines, Hz (default 0.25)\n"
    "  --fmax HZ              highest load line, Hz (default 1000)\n"
    "  --duration S           simulated time including the transient, s (default 30)\n"
    "  --transient S          discarded start, s (default 4; rounded up to whole load periods)\n"
    "  --time-step S          RK4 time step, s (default 2.5e-4; rounded down to divide 1/df)\n";

const char* kServerOptions =
    "server options:\n"
    "  --server HOST:PORT     run on wheelset-server (as a job where the work is long): the same JSON and\n"
    "                         files as the local run (default: run here)\n"
    "  --tls-ca FILE          connect over TLS, trusting the CA certificates (PEM) of FILE\n"
    "  --tls-cert FILE --tls-key FILE  this client's certificate and key (PEM), for a server that\n"
    "                         requires one (mutual TLS: the certificate's common name is your user)\n"
    "  --tls-server-name NAME the name the server's certificate must carry (default the HOST)\n"
    "  --token-file FILE      a file whose first line is your token (default $WHEELSET_TOKEN_FILE)\n";

const char* kExitCodesHead =
    "exit codes:\n"
    "  0  success\n"
    "  1  the model could not solve a valid case (a numerical failure: the message says what and where),\n"
    "     or an internal error\n"
    "  2  invalid input: the message names the option, the case field, the value and the rule; also a\n"
    "     case outside the model's domain, or work over this machine's (or the server's) budget\n";
const char* kExitCodesServer =
    "  3  with --server: the server's job failed or was cancelled\n"
    "  4  with --server: the server is unavailable or busy\n";

std::string exitCodes(const std::string& extra = "") { return kExitCodesHead + extra + kExitCodesServer; }

// The names a study or optimisation --variable takes, and the output names, from the library.
std::string variableAndOutputNames() {
  std::string fields;
  for (const std::string& f : AnalysisCase::numericFields()) fields += (fields.empty() ? "" : ", ") + f;
  std::string outputs;
  for (const CaseOutputInfo& o : caseOutputs()) outputs += (outputs.empty() ? "" : ", ") + std::string(o.name);
  return "variable names (--variable NAME=...): a numeric case field (" + fields +
         ", seed) or any parameter-file key (`wheelset params` lists them with units, e.g.\n"
         "  drive.guidance_stiffness); values in the field's or key's SI unit.\n"
         "output names (--outputs, --objective, --constraint; `wheelset outputs` lists each with its unit,\n"
         "  meaning and cost): " + outputs + "\n";
}

std::string analysis(const std::string& usage, const std::string& what, const std::string& own,
                     const std::string& example, bool excitation = false) {
  return usage + "\n" + what + "\n" + own + kCaseOptions + (excitation ? kExcitationOptions : "") + kServerOptions +
         exitCodes() + "example:\n  " + example + "\n";
}

std::string jobHelp() {
  return std::string(
             "wheelset job start KIND [KIND's options] --server HOST:PORT [--json]\n"
             "wheelset job watch ID | get ID --server HOST:PORT [--out-dir DIR] [--json]\n"
             "wheelset job rerun ID | cancel ID | delete ID --server HOST:PORT [--json]\n"
             "wheelset job list --server HOST:PORT [--state S] [--kind K] [--owner USER] [--page-size N] [--json]\n"
             "Jobs on a wheelset-server: start prints the new job's id; watch prints live progress on stderr,\n"
             "then the result; get prints a job with its result (of any size, streamed). Both print a\n"
             "finished job's result as its command does (its text, or its JSON with --json) and write the\n"
             "command's files into --out-dir (a study's study.csv, an analysis's CSV tables); a job without a\n"
             "result prints its state. rerun starts a new job with a finished job's request and prints its id;\n"
             "cancel stops a job; delete removes a finished job with its events and result; list prints every\n"
             "job with when it was created, how long it waited and ran. Jobs are shown in words (succeeded,\n"
             "study), never as enum names. KIND: optimise, pareto, study, hopf, forced, start-up, bifurcation\n"
             "and the analysis commands, with that command's options (one job per command: give --pads for forced).\n"
             "options:\n"
             "  --server HOST:PORT     the server (required)\n"
             "  --tls-ca FILE          connect over TLS, trusting the CA certificates (PEM) of FILE\n"
             "  --tls-cert FILE --tls-key FILE  this client's certificate and key (PEM), for a server that\n"
             "                         requires one (mutual TLS: the certificate's common name is your user)\n"
             "  --tls-server-name NAME the name the server's certificate must carry (default the HOST)\n"
             "  --token-file FILE      a file whose first line is your token (default $WHEELSET_TOKEN_FILE)\n"
             "  --state queued|running|succeeded|failed|cancelled|interrupted   list: only jobs in this state\n"
             "                         (default: every state)\n"
             "  --kind study|optimisation|forced|analysis   list: only jobs of this kind (default: every kind)\n"
             "  --owner USER           list: only the jobs USER started (default: everybody's)\n"
             "  --page-size N          list: jobs fetched per request, 1..500 (default 100)\n"
             "  --out-dir DIR          watch, get: directory of the job's files (default .)\n"
             "  --json                 get, watch: the command's JSON of the result (the job's state without one);\n"
             "                         start, rerun, cancel, list: the job(s) as JSON, kinds and states in words\n") +
         kExitCodesHead +
         "  3  watch: the job failed or was cancelled\n"
         "  4  the server is unavailable or busy\n"
         "example:\n"
         "  wheelset job start study --variable crown_position_m=0.6:0.9:4 --server localhost:50051\n"
         "  wheelset job watch <ID> --server localhost:50051 --json\n"
         "  wheelset job get <ID> --server localhost:50051 --out-dir out   (prints as `wheelset study` does, writes out/study.csv)\n"
         "  wheelset job rerun <ID> --server localhost:50051\n";
}

std::string designHelp(const std::string& command) {
  if (command == "study")
    return std::string(
               "wheelset study --variable NAME=LO:HI[:LEVELS] ... [--outputs A,B,...] [--design grid|lhs] [options]\n"
               "Evaluates named outputs over a full-factorial grid or a seeded Latin hypercube of case fields or\n"
               "parameter keys, in parallel; writes DIR/study.csv (one row per case: every input, every output,\n"
               "the row's error) and prints a summary (--json: every row).\n"
               "study options:\n"
               "  --variable NAME=LO:HI[:LEVELS]   a study variable from LO to HI in its SI unit (repeatable;\n"
               "                         at least one); LEVELS: grid points (default 5; 1 takes LO)\n"
               "  --outputs A,B,...      outputs per case (default traction_force_rms_n,stability_margin_per_s)\n"
               "  --design grid|lhs      full-factorial grid (the last variable varies fastest) or Latin\n"
               "                         hypercube (default grid)\n"
               "  --samples N            lhs: number of cases (default 16)\n"
               "  --seed-samples N       lhs: seed of the sample (default 1)\n"
               "  --threads N            OpenMP threads (default 0: all cores)\n"
               "  --pads rigid|elastic   rail pad preset of the base case (default rigid)\n"
               "  (operating point default: adhesion-limit)\n") +
           variableAndOutputNames() + kCaseOptions + kExcitationOptions + kServerOptions +
           exitCodes("     (a case that fails records its error in its row; the study goes on and exits 0)\n") +
           "example:\n"
           "  wheelset study --variable crown_position_m=0.6:0.9:4 --variable guidance_stiffness_n_m=5e6:60e6:3 \\\n"
           "    --outputs traction_force_rms_n,stability_margin_per_s --out-dir out\n";
  return std::string(
             "wheelset optimise [--variable NAME=LO:HI ...] [--objective OUTPUT] [--scenario FIELD=V;... ...]\n"
             "                  [--constraint OUTPUT<=V ...] [options]\n"
             "Minimises a named output over one or more scenarios with Ipopt (optionally with output\n"
             "constraints), with live progress on stderr; prints the optimum next to the reference design,\n"
             "linearised and re-checked in the time domain (--out FILE.json: the JSON result also to a file).\n"
             "Default problem (README \"The reference design problem\"): guidance stiffness k_y in [5, 60]\n"
             "MN/m, coupling damping degree zeta_a in [0.01, 0.5], crown position b in [l/4, l/2]; objective\n"
             "the mean traction_force_rms_n at the adhesion limit with rigid and elastic pads (scenarios\n"
             "adhesion-limit-rigid, adhesion-limit-elastic); constraints stability_margin_per_s <= -3 1/s\n"
             "@ descending-branch (creepage ratio 2 at the adhesion-limit case's mu_s) and\n"
             "static_guidance_deflection_m <= 0.003 m @ adhesion-limit-rigid (the nominal torque).\n"
             "The report: each constraint's value, slack and whether it is active, the sensitivity of the\n"
             "optimum to each active bound in the user's units, per variable the objective's variation and\n"
             "feasible range (FLAT when the objective does not choose it), every output of every scenario.\n"
             "optimise options:\n"
             "  --variable NAME=LO:HI  a design variable and its bounds in its SI unit (repeatable; replaces\n"
             "                         the default variables)\n"
             "  --objective OUTPUT     the output minimised (default traction_force_rms_n)\n"
             "  --scenario FIELD=V;FIELD=V   a scenario: the base case with these fields (repeatable; replaces\n"
             "                         the default scenarios and their constraints; weight=W weights it in\n"
             "                         the mean, name=NAME names it, objective=false keeps it out of the\n"
             "                         objective: constraints only)\n"
             "  --aggregate mean|worst the objective over the scenarios: weighted mean or worst case\n"
             "                         (default mean)\n"
             "  --constraint OUTPUT<=V[@SCENARIO]   an output bound (or >=) in the output's unit, at every\n"
             "                         scenario or at the named one (repeatable; added to the default's)\n"
             "  --starts N             Ipopt starts: the start point, then a Latin hypercube (default 1)\n"
             "  --seed-starts N        seed of the further starts (default 1)\n"
             "  --max-iterations N     Ipopt iterations per start (default 100)\n"
             "  --tolerance REL        convergence tolerance relative to the reference objective (default 1e-6)\n"
             "  --threads N            OpenMP threads for the evaluations (default 0: all cores)\n"
             "  --pads rigid|elastic   keep only the objective scenario of these pads (default both)\n"
             "  --out FILE.json        also write the JSON result to FILE.json (default: none)\n"
             "  --no-time-check        skip the time-domain re-check of the optimum and the reference\n"
             "  (operating point default: adhesion-limit)\n") +
         variableAndOutputNames() + kCaseOptions + kExcitationOptions + kServerOptions +
         exitCodes("  3  the optimisation did not converge (the best point is still printed)\n") +
         "example:\n"
         "  wheelset optimise --constraint stability_margin_per_s<=-3 --out optimise.json\n";
}

}  // namespace

std::string paretoHelp() {
  return std::string(
             "wheelset pareto [--objective A] [--versus B[@SCENARIO]] [--points N] [--variable NAME=LO:HI ...]\n"
             "                [--constraint OUTPUT<=V[@SCENARIO] ...] [options]\n"
             "Computes the trade-off between two named outputs of the reference design problem: the Pareto\n"
             "front of A (minimised) against B (lower is better) by the epsilon-constraint method with\n"
             "Ipopt: min A s.t. B <= eps for N values from B at A's optimum to B's own minimum, the other\n"
             "constraints kept, each solve's evaluations in parallel over the cores. Writes pareto.csv and\n"
             "pareto.json into --out-dir; prints the front.\n"
             "pareto options:\n"
             "  --objective A          the output minimised (default traction_force_rms_n)\n"
             "  --versus B[@SCENARIO]  the output traded against it and where it is read (default\n"
             "                         stability_margin_per_s @ descending-branch, the scenario of the\n"
             "                         problem's bound on it, else the first objective scenario)\n"
             "  --points N             points on the front, the two anchors included, 2..200 (default 12)\n"
             "  --variable NAME=LO:HI  design variables (default k_y, zeta_a, b as for optimise)\n"
             "  --constraint OUTPUT<=V[@SCENARIO]   further bounds (added to the reference problem's)\n"
             "  --max-iterations N     Ipopt iterations per solve (default 100)\n"
             "  --tolerance REL        relative convergence tolerance (default 1e-6)\n"
             "  --threads N            OpenMP threads for the evaluations (default 0: all cores)\n"
             "  --out-dir DIR          where pareto.csv and pareto.json go (default .)\n") +
         variableAndOutputNames() + kCaseOptions + kExcitationOptions + kServerOptions +
         exitCodes("  3  the front is not monotone (a solve ended in a local optimum; the points are still written)\n") +
         "example:\n"
         "  wheelset pareto --objective traction_force_rms_n --versus stability_margin_per_s --points 12 --out-dir out\n";
}

std::string commandHelp(const std::string& command) {
  if (command == "compare") return compareUsage();
  if (command == "pareto") return paretoHelp();
  if (command == "study" || command == "optimise") return designHelp(command);
  if (command == "job") return jobHelp();
  if (command == "identify")
    return identifyUsage() + kCaseOptions + kExcitationOptions + kServerOptions +
           exitCodes("     (also: the fit ended without converging, status other than converged or max_iterations)\n") +
           "example:\n"
           "  wheelset identify --measurement frequencies=freqs.csv --free axle.bending_diameter --out fitted.csv\n";
  if (command == "calibrate")
    return calibrateUsage() + kServerOptions +
           exitCodes("     (also: a stage's fit did not converge)\n") + "example:\n  wheelset calibrate --stage 1 --out-dir out\n";
  static const std::map<std::string, std::string> kHelp = {
      {"params", analysis("wheelset params [case options] [--json]",
                          "Prints the parameter set the case resolves to (the embedded reference set or --params\n"
                          "FILE, with --set overrides): every key with its value, unit, provenance and meaning.\n"
                          "Writes no file.",
                          "", "wheelset params --set drive.guidance_stiffness=30e6 --json")},
      {"modes", analysis("wheelset modes [--modes N] [--axle-boxes] [case options] [--json]",
                         "Computes the wheelset's exact torsion and bending natural frequencies; with new wheels and\n"
                         "the reference crown position they are compared with the published ones. Writes no file.",
                         "modes options:\n"
                         "  --modes N              modes listed per model, 1..20 (default 2)\n"
                         "  --axle-boxes           bending with the axle boxes' masses (default without)\n",
                         "wheelset modes --wear worn --modes 3")},
      {"receptance", analysis("wheelset receptance [--model torsion|bending] [--method modal|exact] [grid options] [--out FILE.csv]",
                              "Computes the receptance of the torsion or bending model at its standard probes (amplitude\n"
                              "and phase per frequency); writes DIR/receptance_<model>.csv (or --out FILE.csv).",
                              "receptance options:\n"
                              "  --model torsion|bending   which model (default torsion)\n"
                              "  --method modal|exact   modal superposition or the exact solution (default modal)\n"
                              "  --fmin HZ              lowest frequency, Hz (default 1)\n"
                              "  --fmax HZ              highest frequency, Hz (default 1000)\n"
                              "  --points N             frequencies in the table (default 2000)\n"
                              "  --modes N              modal: modes superposed, 0..50 (default 2)\n"
                              "  --loss-factor ETA      exact: hysteretic loss factor, 1 (default 2 zeta_t of the set)\n"
                              "  --axle-boxes           bending with the axle boxes' masses (default without)\n"
                              "  --out FILE.csv         the table's path (default DIR/receptance_<model>.csv)\n",
                              "wheelset receptance --model bending --method exact --fmax 500 --out bending.csv")},
      {"track", analysis("wheelset track [--pads rigid|elastic|both] [--damping hysteretic|viscous] [grid options]",
                         "Computes the rail point receptance per pad preset and the track's characteristic\n"
                         "frequencies (rail on pad, sleeper on ballast, anti-resonance, cut-on); writes\n"
                         "DIR/rail_receptance_<pads>.csv per preset.",
                         "track options:\n"
                         "  --pads rigid|elastic|both   pad presets computed (default both)\n"
                         "  --fmin HZ              lowest frequency, Hz (default 1)\n"
                         "  --fmax HZ              highest frequency, Hz (default 700; not the load lines' --fmax)\n"
                         "  --points N             frequencies in the table (default 2000)\n"
                         "  (the excitation options below are accepted for a shared --case; they do not change\n"
                         "  this table)\n",
                         "wheelset track --pads elastic --damping viscous --out-dir out", true)},
      {"frf", analysis("wheelset frf [--pads rigid|elastic|both] [--undamped] [grid options]",
                       "Computes the vertical wheelset-bogie-track FRFs per unit roughness (contact force, rail,\n"
                       "wheel, bogie, axle box) and the coupled system's characteristic frequencies; writes\n"
                       "DIR/vertical_frf_<pads>.csv per preset.",
                       "frf options:\n"
                       "  --pads rigid|elastic|both   pad presets computed (default both)\n"
                       "  --fmin HZ              lowest frequency, Hz (default 0.5)\n"
                       "  --fmax HZ              highest frequency, Hz (default 700; not the load lines' --fmax)\n"
                       "  --points N             frequencies in the table (default 4000)\n",
                       "wheelset frf --pads rigid --points 1000 --out-dir out", true)},
      {"spectra", analysis("wheelset spectra [--pads rigid|elastic|both] [--speed M/S] [excitation options]",
                           "Computes the vertical response line spectra and their RMS (contact forces, axle-box\n"
                           "accelerations, ...) for the rail roughness at the running speed; writes\n"
                           "DIR/vertical_spectra_<pads>.csv per preset.",
                           "spectra options:\n"
                           "  --pads rigid|elastic|both   pad presets computed (default both)\n"
                           "  (operating point default: speed, V_n)\n",
                           "wheelset spectra --speed 20 --pads elastic --out-dir out", true)},
      {"forces", analysis("wheelset forces [--duration S] [--sample-rate HZ] [spectra options]",
                          "Synthesises the contact-force time series Q1(t), Q2(t) from the response spectra and\n"
                          "reports the loss of contact (Q <= 0); writes DIR/contact_forces_<pads>.csv per preset.",
                          "forces options:\n"
                          "  --pads rigid|elastic|both   pad presets computed (default both)\n"
                          "  --duration S           length of the series, s (default 5; not the time domain's)\n"
                          "  --sample-rate HZ       samples per second, Hz (default 10000)\n",
                          "wheelset forces --duration 30 --pads rigid --out-dir out", true)},
      {"creep", analysis("wheelset creep [case options] [--json]",
                         "Computes the Polach creep curve F(s), mu(w) at the operating point's speed, Kalker's c11\n"
                         "and the adhesion limit; writes DIR/creep_curve_<condition>.csv.",
                         "  (operating point default: speed, V_n)\n", "wheelset creep --condition wet --out-dir out")},
      {"stationary", analysis("wheelset stationary [case options] [--json]",
                              "Computes the drive's balanced regimes at the operating point, the two creepages of the\n"
                              "nominal torque, the adhesion limit and the nominal-torque speed against mu_s dry and wet;\n"
                              "writes DIR/nominal_torque_speed.csv.",
                              "  (operating point default: speed, V_n)\n", "wheelset stationary --speed 15 --json")},
      {"stability", analysis("wheelset stability [case options] [--json]",
                             "Computes the eigenvalues of the linearised drive at each stationary regime: frequency,\n"
                             "damping ratio and kind of each mode, and the classification. Writes no file.",
                             "  (operating point default: speed, V_n)\n", "wheelset stability --creepage-ratio 2")},
      {"free-motion", analysis("wheelset free-motion [--duration S] [--perturbation P] [case options] [--json]",
                               "Integrates the nonlinear free motion of the drive from its perturbed stationary regime\n"
                               "and detects a limit cycle; writes DIR/free_motion.csv.",
                               "free-motion options:\n"
                               "  --duration S           integrated time, s (default 20)\n"
                               "  --perturbation P       relative perturbation of the regime's rebound and twists, 1\n"
                               "                         (default 0.01)\n"
                               "  (operating point default: speed, V_n)\n",
                               "wheelset free-motion --creepage-ratio 2 --coupling-damping 0.005 --out-dir out")},
      {"hopf", analysis("wheelset hopf [--method sweep|continuation] [--parameter coupling|guidance] [--degrees LIST]\n"
                        "              [case options] [--json]",
                        "Computes the Hopf diagram: stability margin and limit-cycle amplitude of the regime at\n"
                        "K x the adhesion-limit creepage against the coupling or guidance damping degree.\n"
                        "--method sweep: at each of --degrees the eigenvalues and a free motion from the perturbed\n"
                        "regime (limit-cycle detection), in parallel; writes DIR/hopf_<parameter>.csv.\n"
                        "--method continuation: the bifurcation analysis (`wheelset bifurcation --help`) in\n"
                        "coupling_damping_degree or guidance_damping_degree from the largest of --degrees towards the\n"
                        "smallest: the Hopf point located on the continued regime with its first Lyapunov\n"
                        "coefficient, and the cycles born there with their folds; writes DIR/bifurcation_*.csv and\n"
                        "prints the bifurcation's text with the Hopf point (and the thesis's, for coupling).",
                        "hopf options:\n"
                        "  --method sweep|continuation   free-motion sweep or numerical continuation (default sweep)\n"
                        "  --parameter coupling|guidance   the damping degree swept (default coupling)\n"
                        "  --degrees LIST         increasing damping degrees, 1, comma-separated\n"
                        "                         (default 0,0.005,0.01,0.015,0.02,0.03,0.05; continuation: its range)\n"
                        "  --creepage-ratio K     the regime's creepage ratio, 1 (default 2)\n"
                        "  --duration S           sweep: free motion per point, s (default 20)\n"
                        "  --perturbation P       relative perturbation of the regime, 1 (sweep: default 0.01;\n"
                        "                         continuation: also continue the cycle a free motion reaches, default none)\n"
                        "  --points N             continuation: points per branch, 2..2000 (default 400)\n"
                        "  --threads N            sweep: OpenMP threads (default 0: all cores)\n",
                        "wheelset hopf --parameter guidance --degrees 0,0.02,0.05 --out-dir out\n"
                        "  wheelset hopf --method continuation --degrees 0,0.05 --out-dir out")},
      {"forced", analysis("wheelset forced [--method time|linear|both] [--history S] [--harmonics on|off] [case options]\n"
                          "                [excitation options]",
                          "Computes the drive's forced response at the operating point to the rough-track contact\n"
                          "forces, in the time domain and linearised (RMS of traction force, motor and coupling\n"
                          "torque, friction per wheel; loss of contact reported); writes\n"
                          "DIR/drive_spectra_{linear,time}_<pads>.csv and DIR/drive_history_<pads>.csv per preset.",
                          "forced options:\n"
                          "  --method time|linear|both   which responses (default both)\n"
                          "  --history S            seconds of the record written as time histories, s (default 2;\n"
                          "                         0: none)\n"
                          "  --harmonics on|off     the converter's torque harmonics on the motor's fixed supply f1:\n"
                          "                         C_m [1 + a6 cos(2 pi 6 f1 t) + a12 cos(2 pi 12 f1 t)], a_k from\n"
                          "                         converter.harmonic6/12_amplitude; in the time domain and as two\n"
                          "                         more lines of the linearised RMS, listed per order (default off)\n"
                          "  --pads rigid|elastic|both   pad presets computed (default both)\n"
                          "  (operating point default: adhesion-limit, the reference case)\n",
                          "wheelset forced --pads elastic --method linear --json", true)},
      {"motor", analysis("wheelset motor [--supply-frequency LIST] [--points N] [case options] [--json]",
                         "Computes the torque-speed family of the converter-fed traction motor (MODEL.md 5b): one\n"
                         "curve per supply frequency f1 at the phase voltage U1 of the V/f law (U1 = U_b (b + (1 - b)\n"
                         "f1 / f_b) below the base frequency f_b, U_b above: field weakening), from standstill to a\n"
                         "little beyond synchronism (generating, to slip -s_k), with its breakdown torque, slip and\n"
                         "slip frequency. With R1 = 0 and U/f constant the breakdown and its slip frequency do not\n"
                         "change with f1 (the curve shifts along the speed axis); --motor circuit\n"
                         "--stator-resistance-ratio R shows the breakdown falling at low f1, --set\n"
                         "motor.voltage_boost=B the boost restoring it. The thesis's §6.2 Fig. 47 (25, 45, 48, 50 Hz\n"
                         "on a converter-fed stand) has the same shapes, not the values (its stand motor is another).\n"
                         "Writes DIR/motor_torque_speed.csv (supply frequency, U1, rotor speed in rad/s and rpm, train\n"
                         "speed at ideal rolling, slip, torque at the motor and at the wheelset).",
                         "motor options:\n"
                         "  --supply-frequency LIST   supply frequencies f1, Hz, comma-separated, at most 20, each in\n"
                         "                         (0, 400] (default 25,45,48,50 as Fig. 47, and the nominal supply\n"
                         "                         p Omega_sync / 2 pi, 56.23 Hz in the reference set)\n"
                         "  --points N             rotor speeds per curve, 3..10000 (default 201)\n"
                         "  supply law: the set's motor.pole_pairs, motor.base_frequency, motor.base_phase_voltage,\n"
                         "  motor.voltage_boost (--set KEY=V); R1 / X: --stator-resistance-ratio with --motor circuit\n"
                         "  (the operating-point options are accepted for a shared --case; they do not change it)\n",
                         "wheelset motor --motor circuit --stator-resistance-ratio 0.1 --supply-frequency 10,25,50 --out-dir out")},
      {"campbell", analysis("wheelset campbell [--speeds V1:V2:N] [case options] [--json]",
                            "Computes the Campbell diagram of the converter-fed drive (MODEL.md 5b): at each running\n"
                            "speed along the traction characteristic (the starting torque control.start_torque_ratio x\n"
                            "C_n up to V_n, constant power above) the controlled regime (slip-frequency control on the\n"
                            "converter), the damped natural frequencies of the drive linearised there (rotor-shaft,\n"
                            "torsion 1, torsion 2, rebound; none where a mode is not oscillatory) and the converter's\n"
                            "torque harmonics 6 f1 and 12 f1 (amplitudes converter.* of the set) with the linearised\n"
                            "response to them. A crossing of a mode with k f1 is a critical speed, located by\n"
                            "bisection; each is printed with its linearised traction-force and coupling-torque\n"
                            "amplitudes, then the peak. Where the demand exceeds the adhesion limit (a wet rail) the\n"
                            "regime is held just below the limit, as an anti-slip control would (adhesion_limited = 1).\n"
                            "Writes DIR/campbell.csv (per speed: speed, supply and slip frequency, voltage, torque,\n"
                            "creepage, adhesion_limited, the four mode frequencies and damping ratios, order6/order12\n"
                            "frequencies and amplitudes) and DIR/campbell_crossings.csv.",
                            "campbell options:\n"
                            "  --speeds V1:V2:N       speeds from V1 to V2, m/s (not km/h), N points, 2..5000\n"
                            "                         (default 1.389:33.33:200, i.e. 5 to 120 km/h)\n"
                            "  traction characteristic: the set's drive.nominal_wheelset_torque, drive.nominal_speed,\n"
                            "  control.start_torque_ratio; supply: motor.* (--set KEY=V); the rail: --condition, --mu-s\n"
                            "  (--speed, --creepage-ratio and --operating-point are refused: the speeds are --speeds)\n",
                            "wheelset campbell --condition wet --mu-s 0.30 --speeds 1.5:33:300 --out-dir out")},
      {"start-up", analysis("wheelset start-up [--from-speed V] [--to-speed V] [--max-duration S] [--output-rate HZ]\n"
                            "                  [--burst-threshold N] [--anti-slip on|off] [--harmonics on|off]\n"
                            "                  [--rough-rails on|off] [case options] [excitation options] [--json]",
                            "Simulates the train's start-up on the converter (MODEL.md 5b) in the time domain (RK4): the\n"
                            "drive of MODEL.md 5 with the train's motion (m_eq dV/dt = T - resistance / n_d - gradient;\n"
                            "train.* of the set), the slip-frequency control of the traction characteristic, the\n"
                            "anti-slip control, the converter's torque harmonics and the rough rails' contact forces,\n"
                            "from --from-speed until --to-speed, wheel spin or --max-duration. Prints the outcome\n"
                            "(reached in X s, or wheel spin at V), the peak and RMS outputs, the events (descending\n"
                            "branch, stick-slip, anti-slip, wheel spin) and the critical speeds passed (the Campbell\n"
                            "crossings in the run's speed range, with the time the run passes each). A long run: on\n"
                            "--server it is a job (cancellable with `wheelset job cancel ID`). Writes\n"
                            "DIR/start_up_history.csv (time, speed, distance, f1, demand, torque factor, creepages,\n"
                            "measured and adhesion-limit creepage, traction force, motor and coupling torques, friction\n"
                            "forces) and DIR/start_up_events.csv (time, speed_kmh, event, duration, frequency,\n"
                            "amplitude).",
                            "start-up options:\n"
                            "  --from-speed V         starting speed, m/s (not km/h), >= the drive's lowest running speed\n"
                            "                         (default 1.389 = 5 km/h)\n"
                            "  --to-speed V           target speed, m/s, > --from-speed (default 19.44 = 70 km/h)\n"
                            "  --max-duration S       the run stops here if the target is not reached, s, <= 3600\n"
                            "                         (default 300)\n"
                            "  --output-rate HZ       recorded samples per second, Hz, at most 1 / (2 --time-step), rounded\n"
                            "                         to whole steps per sample (default 500; --max-duration x\n"
                            "                         --output-rate <= 4e5 samples)\n"
                            "  --burst-threshold N    traction-force oscillation amplitude on the descending branch that\n"
                            "                         counts towards a stick-slip burst, N (default 0: a tenth of the\n"
                            "                         nominal tractive force C_n / R)\n"
                            "  --anti-slip on|off     the anti-slip control (default on; thresholds control.* of the set)\n"
                            "  --harmonics on|off     the converter's torque harmonics 6 f1, 12 f1 (default on)\n"
                            "  --rough-rails on|off   contact-force variation from the rough rails (default on; the\n"
                            "                         excitation options below shape it; --pads rigid|elastic, default rigid)\n"
                            "  (--time-step is the RK4 step; --duration and --transient are refused, as are --speed,\n"
                            "  --creepage-ratio and --operating-point: the speeds are --from-speed and --to-speed)\n",
                            "wheelset start-up --condition wet --mu-s 0.30 --set control.start_torque_ratio=1.4 --out-dir out",
                            true)},
      {"bifurcation",
       analysis("wheelset bifurcation --parameter NAME --from LO --to HI [--second NAME --second-range LO:HI]\n"
                "                     [--perturbation P] [--points N] [--segments M] [--steps-per-period N]\n"
                "                     [case options] [--json]",
                "Computes the bifurcation diagram of the drive (MODEL.md 5) by numerical continuation: the\n"
                "stationary regime of the case's operating point continued in one case field or parameter key\n"
                "from --from towards --to (pseudo-arclength, the eigenvalues of the linearised drive at every\n"
                "point), its Hopf points (with the first Lyapunov coefficient l1: < 0 supercritical, a stable\n"
                "limit cycle is born on the unstable side; > 0 subcritical, an unstable cycle exists on the stable\n"
                "side) and folds; the branch of limit cycles born at each Hopf point (at most 4), continued by\n"
                "multiple shooting with their Floquet multipliers, folds of cycles (LP), period doublings (PD) and\n"
                "Neimark-Sacker points (NS); with --perturbation also the cycle a free-motion simulation reaches\n"
                "from the regime perturbed by P at --from. With --second: the curves of Hopf points and of folds\n"
                "of cycles in the plane of the two parameters (between them a stable regime and a stable\n"
                "stick-slip cycle coexist). Prints the special points and why each branch ended. A long\n"
                "analysis: on --server it is a job (progress per branch point; `wheelset job cancel ID`).\n"
                "Writes DIR/bifurcation_equilibria.csv (parameter, second, stable 0/1, unstable eigenvalues,\n"
                "max_real_part_per_s and its frequency, event \"\"|Hopf|fold, first_lyapunov, traction_force_n,\n"
                "coupling_torque_nm, creepage_wheel1), DIR/bifurcation_cycles.csv (branch, origin \"hopf N\"|\n"
                "simulation, parameter, second, period_s, frequency_hz, the amplitudes (half peak-to-peak) of\n"
                "traction_force, coupling_torque, creepage_wheel1, rebound, wheel_twist, max_multiplier_modulus,\n"
                "unstable, stable, event \"\"|fold|period doubling|Neimark-Sacker, or Hopf: the zero-amplitude\n"
                "cycle at a Hopf point) and with --second\n"
                "DIR/bifurcation_hopf_curve.csv and DIR/bifurcation_fold_curve.csv (curve, p1, p2, frequency_hz,\n"
                "first_lyapunov or period_s). The JSON carries the case, the request, the speed, the special points\n"
                "(kind, parameter, frequency, l1, period, amplitudes, multipliers) and each branch's end.\n"
                "Plot: clients/python/wheelset_plots.py bifurcation (amplitude against the parameter).",
                "bifurcation options:\n"
                "  --parameter NAME       the case field or parameter key continued, in its SI unit (required;\n"
                "                         e.g. coupling_damping_degree, guidance_damping_degree, static_friction,\n"
                "                         drive.guidance_stiffness; `wheelset params` lists the keys)\n"
                "  --from LO              where the branch starts, the parameter's unit (required)\n"
                "  --to HI                where it runs to (required; != --from; either order)\n"
                "  --second NAME          a second case field or parameter key: two-parameter curves (default\n"
                "                         none; needs --second-range)\n"
                "  --second-range LO:HI   the second parameter's range, its unit (with --second)\n"
                "  --perturbation P       also continue the cycle a free motion from the regime perturbed by P\n"
                "                         (relative, 0 < P <= 100; the undamped drive's stick-slip cycle needs >= 2)\n"
                "                         reaches at --from (default: none)\n"
                "  --points N             points per branch at most, 2..2000 (default 400)\n"
                "  --segments M           shooting segments per cycle, 1..64 (default 4)\n"
                "  --steps-per-period N   RK4 steps over one period, a multiple of --segments, >= 8 per\n"
                "                         segment, <= 20000; 0: chosen so the fastest mode turns <= 0.1 rad a\n"
                "                         step, at least 400 (default 0)\n"
                "  (operating point default: speed, V_n; --creepage-ratio K puts the regime on the descending\n"
                "  branch, where the drive's stick-slip cycles live: at K = 2 with the set's mu_0 0.55 the\n"
                "  coupling Hopf point is near 0.052; with --mu-s 0.2958, `wheelset hopf`'s regime, near 0.012)\n",
                "wheelset bifurcation --parameter coupling_damping_degree --from 0.1 --to 0 --creepage-ratio 2 --out-dir out")},
  };
  if (command == "outputs") return outputsUsage();
  if (command == "server-info") return serverInfoUsage();
  const auto it = kHelp.find(command);
  if (it == kHelp.end()) return "no help for " + command + "\n";
  return it->second;
}

}  // namespace wheelset::cli
