// wheelset calibrate: the reference set fitted to the thesis's published figures it misses
// (issue 8 §3). A front-end only: the stages, fits and files are the optimiser library's
// calibration report (wheelset/optimiser/calibration_report.hpp), run here or on --server.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis_command.hpp"
#include "args.hpp"
#include "commands.hpp"
#include "identification_output.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/calibration_report.hpp"

namespace wheelset::cli {

namespace {

const char* kCalibrateUsage =
    "usage: wheelset calibrate [--out-dir DIR] [--stage 1|all] [--motor-torque-reading R] [--threads N]\n"
    "                          [--json] [--server HOST:PORT [--token-file FILE]] [--help]\n"
    "Fits the estimates of the reference set to the thesis's published figures (MODEL.md 6):\n"
    "  stage 1a  axle.bending_diameter to the bending frequencies 80.3 / 213.1 Hz\n"
    "  stage 1b  pad stiffnesses (elastic, rigid), ballast stiffness and sleeper mass to the\n"
    "            wheelset-on-track peaks 40 / 36 Hz and the rail anti-resonances 200 / 150 Hz\n"
    "  stage 2   guidance and coupling damping degrees, wheelset.modal_damping_ratio and the\n"
    "            roughness level offset to the forced-response RMS at the adhesion limit\n"
    "            (traction force, motor torque, friction per wheel; rigid and elastic pads)\n"
    "--motor-torque-reading electromagnetic|coupling: the published motor torque as the motor's\n"
    "            electromagnetic torque (motor_torque_rms_nm) or the torque the coupling transmits\n"
    "            (coupling_torque_rms_nm), both at the wheelset; default READING_DEFAULT, the one\n"
    "            that fits better\n"
    "Each stage is its own fit, starting from the previous stage's set. Writes DIR/lema_calibrated.csv\n"
    "(every key of the reference set, provenance 'fit' for the fitted ones; default DIR '.') and\n"
    "DIR/lema_calibrated_residuals.csv, prints the residual table and the largest deviation.\n"
    "--stage 1|all: 1 runs the frequency stages only (default all). --threads N: OpenMP threads\n"
    "(default 0: all cores). --out-dir DIR: default '.'. The roughness level offset is a case field, not a\n"
    "parameter key: it is printed and in the JSON, not in the file. The shipped file is\n"
    "  wheelset calibrate --out-dir solver/data\n"
    "--json prints stages (each identification result), residuals, largest_deviation,\n"
    "roughness_level_offset_db and the written paths on stdout.\n"
    "--server HOST:PORT runs the stages as a job on the server (--threads is the server's own): the\n"
    "same JSON and files as the local run.\n";

}  // namespace

// The command's text output, from the report's summary (the same on both routes).
void printCalibration(const nlohmann::json& j) {
  for (const auto& s : j["stages"]) {
    std::cout << "stage " << s.value("name", "") << ": " << s.value("description", "") << '\n';
    if (s.contains("screening")) {
      std::cout << "  screening fit of every free parameter:\n";
      printIdentificationSummary(std::cout, s["screening"], "    ");
      std::cout << "  determined by the data (identifiable, off the bounds, std < value; offset std < 3 dB):";
      for (const auto& name : s["screening"]["correlation"]["names"])
        if (s["determined"].value(name.get<std::string>(), false)) std::cout << ' ' << name.get<std::string>();
      std::cout << "\n  refit with those only, the others at the stage-1 set:\n";
    }
    printIdentificationSummary(std::cout, s, "  ");
  }
  if (j.value("status", "") != "converged") return;
  std::cout << "residual table (" << j["residual_table"].get<std::string>() << "):\n";
  std::cout << "  stage       quantity                                      measured   reference  calibrated  deviation\n";
  for (const auto& r : j["residuals"]) {
    std::string q = r.value("quantity", "") + " [" + r.value("unit", "") + "]";
    q.resize(std::max<std::size_t>(q.size(), 44), ' ');
    std::string st = r.value("stage", "");
    st.resize(std::max<std::size_t>(st.size(), 11), ' ');
    std::cout << "  " << st << ' ' << q << std::setw(9) << formatFixed(r["measured"], 1) << std::setw(12)
              << formatFixed(r["model_reference"], 1) << std::setw(12) << formatFixed(r["model_calibrated"], 1) << std::setw(9)
              << formatFixed(r["deviation_percent"], 1) << " %\n";
  }
  const nlohmann::json& worst = j["largest_deviation"];
  if (!worst.is_null())
    std::cout << "largest deviation: " << worst.value("stage", "") << ' ' << worst.value("quantity", "") << ' '
              << formatFixed(worst["deviation_percent"], 1) << " %\n";
  if (j.value("stage", "") == "all") {
    const double offset = j["roughness_level_offset_db"];
    std::cout << "roughness_level_offset_db = " << offset << " (a case field: --roughness-offset " << offset << ")\n"
              << "note: " << j.value("motor_torque_note", "") << '\n';
  }
  std::cout << "wrote " << j["parameters_file"].get<std::string>() << " and " << j["residual_table"].get<std::string>()
            << '\n';
}

std::string calibrateUsage() {
  std::string u = kCalibrateUsage;
  const std::string placeholder = "READING_DEFAULT";
  return u.replace(u.find(placeholder), placeholder.size(), optimiser::kDefaultMotorTorqueReading);
}

int runCalibrate(const std::vector<std::string>& argv) {
  for (const std::string& s : argv)
    if (s == "--help") {
      std::cout << calibrateUsage();
      return 0;
    }
  std::set<std::string> names = {"out-dir", "threads"};
  for (const auto& o : optimiser::calibrateOptionNames()) names.insert(o);
  for (const auto& o : remoteOptionNames()) names.insert(o);
  const Args a(argv, names, {"json"});
  const std::filesystem::path dir = a.text("out-dir", ".");
  if (!std::filesystem::is_directory(dir))
    throw ValidationError("--out-dir", "'" + dir.string() + "'", "--out-dir is an existing directory");
  std::map<std::string, std::string> values;
  for (const auto& o : optimiser::calibrateOptionNames())
    if (a.has(o)) values[o] = a.text(o, "");
  const AnalysisOptions options(values, "--");

  ProgressLine progress("calibrate");
  AnalysisReport r;
  if (a.has("server")) {
    v1::AnalysisRequest request;  // no case: the stages start from the embedded reference set
    for (const auto& [k, v] : values) (*request.mutable_options())[k] = v;
    r = RemoteClient::fromArgs(a).analyse(optimiser::kCalibrateAnalysis, request,
                                          [&progress](const v1::JobEvent& e) { progress.update(describeEvent(e)); });
  } else {
    r = optimiser::calibrationReport(options, a.integer("threads", 0), fitMonitor(progress));
  }
  const bool ok = r.summary.value("status", "") == "converged";
  progress.update(r.summary.value("status", ""), true);
  progress.finish();
  writeTables(a, r);  // lema_calibrated.csv and lema_calibrated_residuals.csv into --out-dir

  if (a.flag("json")) std::cout << r.summary.dump(2) << '\n';
  else printCalibration(r.summary);
  return ok ? 0 : 1;
}

}  // namespace wheelset::cli
