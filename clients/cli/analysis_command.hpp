#pragma once
// The commands that are one library analysis of a case (modes, receptance, track, frf, spectra,
// forces, creep, stationary, stability, forced): options -> case + analysis options, the
// analysis run locally or on --server, then the same output either way (JSON on stdout with
// --json, else the command's text; its tables written as CSV files, warnings on stderr).

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "args.hpp"
#include "wheelset/case/analyses.hpp"

namespace wheelset::cli {

struct AnalysisCommand {
  AnalysisKind kind;
  /// The operating point without --case (vertical and drive commands: the given speed).
  OperatingPointKind default_point = OperatingPointKind::kSpeed;
  /// The case reads the excitation, vertical-model and time-domain options too.
  bool excitation_options = false;
  /// One case per pad preset (--pads elastic|rigid|both, default both), reported under
  /// "presets" / <preset>.
  bool per_pad_preset = false;
  /// --undamped removes the vertical model's damping (vertical commands), not the drive's.
  bool undamped_is_vertical = false;
  /// Analysis options that are flags (no value).
  std::set<std::string> flag_options;
  /// The text output of the merged JSON.
  std::function<void(const nlohmann::json&)> print;
};

/// Writes a report's tables (into --out-dir, or --out for a single table) and its files (into
/// --out-dir), points the summary at them and prints the warnings on stderr.
void writeTables(const Args& a, AnalysisReport& r);

int runAnalysisCommand(const AnalysisCommand& command, const std::vector<std::string>& argv);

/// The command's JSON of its reports: one report's summary, or each under "presets"/<pads> for a
/// per-preset command (`pads` the report's case's preset, e.g. "elastic").
void addReport(const AnalysisCommand& command, const std::string& pads, nlohmann::json summary, nlohmann::json& out);

/// Each analysis command's definition (its file), so that `job get|watch` print an analysis
/// job's report as the command does.
AnalysisCommand analysisCommand(AnalysisKind kind);
AnalysisCommand paramsCommand();
AnalysisCommand modesCommand();
AnalysisCommand receptanceCommand();
AnalysisCommand trackCommand();
AnalysisCommand frfCommand();
AnalysisCommand spectraCommand();
AnalysisCommand forcesCommand();
AnalysisCommand driveCommand(AnalysisKind kind);  // creep, stationary, stability, free-motion
AnalysisCommand forcedCommand();
AnalysisCommand motorCommand();
AnalysisCommand campbellCommand();
AnalysisCommand startUpCommand();
AnalysisCommand bifurcationCommand();
/// The text output of the analyses run by their own commands (hopf, calibrate; identify's is
/// printIdentificationSummary), from the report's summary.
void printHopf(const nlohmann::json& summary);
void printCalibration(const nlohmann::json& summary);
/// The bifurcation analysis's text (`bifurcation`, and `hopf --method continuation`).
void printBifurcationReport(const nlohmann::json& summary);

}  // namespace wheelset::cli
