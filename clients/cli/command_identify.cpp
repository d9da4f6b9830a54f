// wheelset identify: fit parameter-file keys and numeric case fields to measurement files
// (issue 8 §3). A front-end only: the measurements are parsed, the models evaluated and the fit
// made by the optimiser library (wheelset/optimiser/identification.hpp).
#include <algorithm>
#include <fstream>
#include <iostream>

#include "case_options.hpp"
#include "commands.hpp"
#include "identification_output.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "report_message.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/identification_report.hpp"

namespace wheelset::cli {

namespace {

const char* kIdentifyUsage =
    "usage: wheelset identify --measurement KIND=FILE [--measurement ...] --free KEY[=LO:HI] [--free ...]\n"
    "                         [--loss none|huber|cauchy] [--loss-scale S] [--threads N] [--max-iterations N]\n"
    "                         [--sigma-rel S] [--fd-step H] [--out FILE.csv] [--residuals FILE.csv] [--json]\n"
    "                         [--server HOST:PORT [--token-file FILE]]\n"
    "                         [case options: --case FILE --params FILE --set KEY=VALUE,... --pads --damping\n"
    "                          --wear --crown-position --modes --roughness-offset ...]\n"
    "Fits the free parameters (parameter-file keys or numeric case fields; positive ones in log space,\n"
    "default bounds a decade either side of the case's value) to the measurements, by Ceres.\n"
    "identify options:\n"
    "  --measurement KIND=FILE   a measurement file of that kind (repeatable; at least one)\n"
    "  --free KEY[=LO:HI]     a fitted parameter and its bounds in its SI unit (repeatable)\n"
    "  --loss none|huber|cauchy   robust loss on the weighted residuals (default none)\n"
    "  --loss-scale S         weighted-residual size where the robust loss bends (default 1)\n"
    "  --threads N            OpenMP threads (default 0: all cores)\n"
    "  --max-iterations N     Ceres iterations (default 50)\n"
    "  --sigma-rel S          relative standard deviation of rows without sigma_rel (default 0.05)\n"
    "  --fd-step H            relative finite-difference step, 0 < H < 0.1 (default 6e-6, or 1e-3 when a\n"
    "                         located frequency is fitted)\n"
    "  --out FILE.csv         the fitted parameter file (default: none)\n"
    "  --residuals FILE.csv   the residual table (default: none)\n"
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
    "correlation, residuals, cost, case and status on stdout.\n"
    "--server HOST:PORT runs the fit as a job on the server (the files travel as text; --threads is the\n"
    "server's own): the same JSON and files as the local run.\n";

// Writes text to the path of option --`option`.
void writeText(const std::string& path, const std::string& option, const std::function<void(std::ostream&)>& write) {
  std::ofstream f(path);
  if (!f) throw ValidationError("--" + option, "'" + path + "'", "the path can be written");
  write(f);
  if (!f) throw ValidationError("--" + option, "'" + path + "'", "the path can be written");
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
  for (const auto& o : remoteOptionNames()) opts.insert(o);
  const Args a(argv, opts, caseFlagNames(), {"measurement", "free"});
  AnalysisCase base = caseFromArgs(a, OperatingPointKind::kAdhesionLimit);
  // caseFromArgs leaves the pads to the commands (several take "both"): one preset here, the one
  // the kind "rail" and the unsuffixed vertical frequencies use.
  if (a.has("pads")) base.pads = parsePadPreset(a.text("pads", ""), "--pads");

  // The identification's options, as the library reads them (--free joined into one list).
  std::map<std::string, std::string> values;
  for (const std::string& name : optimiser::identifyOptionNames())
    if (name != "free" && a.has(name)) values[name] = a.text(name, "");
  std::string free;
  for (const std::string& f : a.values("free")) free += (free.empty() ? "" : ",") + f;
  if (free.empty()) throw ValidationError("--free", "(missing)", "at least one --free KEY[=LO:HI]");
  values["free"] = free;
  const AnalysisOptions options(values, "--");

  std::vector<optimiser::MeasurementText> data;
  for (const std::string& m : a.values("measurement")) {
    const auto eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size())
      throw ValidationError("--measurement", "'" + m + "'", "--measurement is KIND=FILE");
    data.push_back(optimiser::readMeasurementText(m.substr(0, eq), m.substr(eq + 1)));
  }
  if (data.empty()) throw ValidationError("--measurement", "(missing)", "at least one --measurement KIND=FILE");

  ProgressLine progress("identify");
  AnalysisReport r;
  if (a.has("server")) {
    v1::AnalysisRequest request = proto::toRequest(base, options);
    for (const auto& m : data) {
      v1::MeasurementFile* f = request.add_measurements();
      f->set_kind(m.kind);
      f->set_origin(m.origin);
      f->set_text(m.text);
    }
    r = RemoteClient::fromArgs(a).analyse(optimiser::kIdentifyAnalysis, request,
                                          [&progress](const v1::JobEvent& e) { progress.update(describeEvent(e)); });
  } else {
    r = optimiser::identificationReport(base, data, options, a.integer("threads", 0), fitMonitor(progress));
  }
  const std::string status = r.summary.value("status", "");
  progress.update(status, true);
  progress.finish();

  if (a.has("out")) {
    const auto file = std::find_if(r.files.begin(), r.files.end(), [](const ReportFile& f) { return f.json_pointer == "/out"; });
    if (file == r.files.end()) {
      std::cerr << "warning: the fit did not succeed (" << status << "): no parameter file written to " << a.text("out", "")
                << '\n';
    } else {
      writeText(a.text("out", ""), "out", [&](std::ostream& f) { f << file->text; });
      r.summary["out"] = a.text("out", "");
    }
  }
  if (a.has("residuals")) {
    writeText(a.text("residuals", ""), "residuals", [&](std::ostream& f) { writeCsv(f, r.tables.at(0)); });
    r.summary["residual_table"] = a.text("residuals", "");
  }
  for (const std::string& w : r.warnings) std::cerr << "warning: " << w << '\n';

  if (a.flag("json")) std::cout << r.summary.dump(2) << '\n';
  else printIdentificationSummary(std::cout, r.summary);
  return status == "converged" || status == "max_iterations" ? 0 : 1;
}

}  // namespace wheelset::cli
