#include "local_budget.hpp"
#include "analysis_command.hpp"

#include <fstream>
#include <iostream>

#include "case_options.hpp"
#include "common.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "wheelset/numerics/progress.hpp"
#include "vertical_common.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

void writeTables(const Args& a, AnalysisReport& r) {
  for (const ReportTable& t : r.tables) {
    const std::string path = a.has("out") && r.tables.size() == 1 ? a.text("out", "") : outputFile(a, t.name + ".csv");
    std::ofstream f(path);
    if (!f) throw ValidationError(a.has("out") ? "--out" : "--out-dir", "'" + path + "'", "the output file is writable");
    writeCsv(f, t);
    if (!t.json_pointer.empty()) r.summary[nlohmann::json::json_pointer(t.json_pointer)] = path;
  }
  for (const ReportFile& file : r.files) {
    const std::string path = outputFile(a, file.name);
    std::ofstream f(path);
    if (!f) throw ValidationError("--out-dir", "'" + path + "'", "the output file is writable");
    f << file.text;
    if (!f) throw ValidationError("--out-dir", "'" + path + "'", "the output file is writable");
    if (!file.json_pointer.empty()) r.summary[nlohmann::json::json_pointer(file.json_pointer)] = path;
  }
  for (const std::string& w : r.warnings) std::cerr << "warning: " << w << '\n';
}

void addReport(const AnalysisCommand& command, const std::string& pads, nlohmann::json summary, nlohmann::json& out) {
  if (command.per_pad_preset) out["presets"][pads] = std::move(summary);
  else out = std::move(summary);
}

AnalysisCommand analysisCommand(AnalysisKind kind) {
  switch (kind) {
    case AnalysisKind::kParameters: return paramsCommand();
    case AnalysisKind::kModes: return modesCommand();
    case AnalysisKind::kReceptance: return receptanceCommand();
    case AnalysisKind::kTrack: return trackCommand();
    case AnalysisKind::kFrf: return frfCommand();
    case AnalysisKind::kSpectra: return spectraCommand();
    case AnalysisKind::kForces: return forcesCommand();
    case AnalysisKind::kCreep:
    case AnalysisKind::kStationary:
    case AnalysisKind::kStability:
    case AnalysisKind::kFreeMotion: return driveCommand(kind);
    case AnalysisKind::kForced: return forcedCommand();
    case AnalysisKind::kMotor: return motorCommand();
    case AnalysisKind::kCampbell: return campbellCommand();
    case AnalysisKind::kStartUp: return startUpCommand();
    case AnalysisKind::kBifurcation: return bifurcationCommand();
  }
  throw std::logic_error("analysisCommand: unknown analysis kind");
}

int runAnalysisCommand(const AnalysisCommand& command, const std::vector<std::string>& argv) {
  const std::set<std::string>& analysis_options = analysisOptionNames(command.kind);
  std::set<std::string> options = command.excitation_options ? caseOptionNames() : driveCaseOptionNames();
  std::set<std::string> flags = caseFlagNames();
  if (!command.excitation_options) flags.erase("equal-phases");
  for (const auto& o : analysis_options) (command.flag_options.count(o) ? flags : options).insert(o);
  for (const auto& o : remoteOptionNames()) options.insert(o);
  if (command.per_pad_preset) options.insert("pads");
  if (command.kind == AnalysisKind::kReceptance) options.insert("out");
  const Args a(argv, options, flags);

  AnalysisCase base = caseFromArgs(a, command.default_point, command.excitation_options, analysis_options);
  if (command.undamped_is_vertical && a.flag("undamped")) {
    base.drive_undamped = false;
    base.vertical_undamped = true;
  }
  std::map<std::string, std::string> values;
  for (const auto& o : analysis_options) {
    if (command.flag_options.count(o)) {
      if (a.flag(o)) values[o] = "true";
    } else if (a.has(o)) {
      values[o] = a.text(o, "");
    }
  }
  const AnalysisOptions analysis(values, "--");

  // One case with excitation options (start-up): --pads picks its preset.
  if (!command.per_pad_preset && command.excitation_options && a.has("pads"))
    base.pads = parsePadPreset(a.text("pads", ""), "--pads");
  std::vector<AnalysisCase> cases = {base};
  if (command.per_pad_preset) {
    // --pads (default both); a --case file without --pads keeps its own preset.
    const std::vector<PadPreset> presets =
        !a.has("pads") && a.has("case") ? std::vector<PadPreset>{base.pads} : padPresets(a);
    cases.clear();
    for (PadPreset p : presets) {
      AnalysisCase c = base;
      c.pads = p;
      cases.push_back(c);
    }
  }
  // `job start` starts one job per command: refuse a second preset rather than drop it.
  if (detachJobs() && cases.size() > 1)
    throw ValidationError("--pads", "both", "job start runs one case: give --pads rigid or --pads elastic");
  std::unique_ptr<RemoteClient> remote;
  if (a.has("server")) remote = std::make_unique<RemoteClient>(RemoteClient::fromArgs(a));

  nlohmann::json out;
  for (const AnalysisCase& c : cases)
    if (!remote) checkLocalBudget(estimateAnalysis(command.kind, c, analysis), "the " + std::string(toString(command.kind)) + " analysis");
  for (const AnalysisCase& c : cases) {
    // Live progress on stderr from the analyses that report it (the start-up), local or a job's.
    ProgressLine line(std::string(toString(command.kind)));
    bool shown = false;
    const auto show = [&](const std::string& text, bool last) {
      line.update(text, /*force=*/last);
      shown = true;
    };
    AnalysisReport r;
    if (remote) {
      r = remote->analyse(command.kind, c, analysis, [&](const v1::JobEvent& e) {
        if (e.evaluations_total() > 0 && !e.message().empty())
          show(e.message(), e.evaluations_done() >= e.evaluations_total());
      });
    } else {
      const ProgressScope progress([&](const Progress& p) { show(p.message, p.done >= p.total); });
      r = runAnalysis(command.kind, c, analysis);
    }
    if (shown) line.finish();
    writeTables(a, r);
    addReport(command, std::string(toString(c.pads)), std::move(r.summary), out);
  }
  if (a.flag("json")) std::cout << out.dump(2) << '\n';
  else command.print(out);
  return 0;
}

}  // namespace wheelset::cli
