// wheelset job start KIND [options] | watch ID | get ID | rerun ID | list | cancel ID | delete ID:
// the server's jobs from the command line. `start` runs KIND's own command with --server and stops
// once its job is accepted; `watch` follows a job with a live progress line; `watch` and `get`
// print a finished job's result as its command does (the same printers, the same JSON, the same
// files into --out-dir). Users see jobs in words (succeeded, optimisation), never enum names.
#include <cstdio>
#include <iostream>
#include <map>

#include "analysis_command.hpp"
#include "commands.hpp"
#include "identification_output.hpp"
#include "job_json.hpp"
#include "job_start.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "remote_design.hpp"
#include "design_message.hpp"
#include "enum_word.hpp"
#include "report_message.hpp"
#include "pareto_output.hpp"
#include "study_output.hpp"
#include "translate.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/calibration_report.hpp"
#include "wheelset/optimiser/design_report.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/optimiser/identification_report.hpp"

namespace wheelset::cli {

namespace {

void printJobLine(const v1::Job& j) {
  std::string kind = kindName(j.kind());
  if (j.request().has_analysis()) kind += " " + j.request().analysis().analysis();
  std::printf("%s  %-22s %-11s %s%s%s%s\n", j.job_id().c_str(), kind.c_str(), stateName(j.state()).c_str(),
              jobTimes(j).c_str(), j.owner().empty() ? "" : (", owner " + j.owner()).c_str(),
              j.rerun_of().empty() ? "" : (", rerun of " + j.rerun_of()).c_str(),
              j.error_message().empty() ? "" : ("  " + j.error_message()).c_str());
}

// An analysis job's report as its command prints it (hopf, identify and calibrate print their own).
void printAnalysis(const Args& a, const std::string& analysis, AnalysisReport r) {
  writeTables(a, r);
  const bool json = a.flag("json");
  if (analysis == optimiser::kHopfAnalysis || analysis == optimiser::kIdentifyAnalysis ||
      analysis == optimiser::kCalibrateAnalysis) {
    if (json) std::cout << r.summary.dump(2) << '\n';
    else if (analysis == optimiser::kHopfAnalysis) printHopf(r.summary);
    else if (analysis == optimiser::kIdentifyAnalysis) printIdentificationSummary(std::cout, r.summary);
    else printCalibration(r.summary);
    return;
  }
  const AnalysisCommand command = analysisCommand(parseAnalysisKind(analysis, "the job's analysis"));
  const std::string pads = r.summary.contains("case") ? r.summary["case"].value("pads", "") : "";
  nlohmann::json out;
  addReport(command, pads, std::move(r.summary), out);
  if (json) std::cout << out.dump(2) << '\n';
  else command.print(out);
}

// A forced-response job's values (StartForced: no command of its own prints them).
void printForcedValues(const Args& a, const v1::ForcedResult& f) {
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [k, v] : f.values()) values[k] = v;
  if (a.flag("json")) {
    std::cout << nlohmann::json{{"values", values}, {"static_friction", f.static_friction()},
                                {"speed_m_s", f.speed_m_s()},
                                {"case", f.case_json().empty() ? nlohmann::json::object() : nlohmann::json::parse(f.case_json())}}
                     .dump(2)
              << '\n';
    return;
  }
  std::printf("forced response at %.4f m/s, mu_s %.4f:\n", f.speed_m_s(), f.static_friction());
  for (const auto& [k, v] : values.items()) std::printf("  %-38s %.6g %s\n", k.c_str(), v.get<double>(), info(parseCaseOutput(k)).unit);
}

// An optimisation job's result as `wheelset optimise` prints it (designJson / designText), its
// history from the job's events.
void printOptimisation(const Args& a, const v1::Job& j, const std::vector<v1::JobEvent>& events) {
  if (j.result().optimisation().has_pareto()) {  // a Pareto front: as `wheelset pareto` prints it
    printPareto(a, server::toParetoSpec(j.request().optimisation()), proto::fromMessage(j.result().optimisation().pareto()),
                std::max(0.0, jobSeconds(j.started_unix_ms(), j.finished_unix_ms())));
    return;
  }
  const optimiser::DesignProblem p = server::toDesignProblem(j.request().optimisation());
  std::vector<optimiser::NlpProgress> history;
  for (const v1::JobEvent& e : events)
    if (e.iteration() > 0 || e.start() > 0 || !e.current_point().empty()) history.push_back(toProgress(e, p));
  const optimiser::DesignResult r = fromResult(j.result().optimisation(), std::move(history));
  if (a.flag("json")) {
    nlohmann::json out = optimiser::designJson(p, r);
    out["wall_time_s"] = std::max(0.0, jobSeconds(j.started_unix_ms(), j.finished_unix_ms()));
    out["threads"] = optimiser::resolveThreads(0);  // as `optimise --server` prints: this machine's
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << optimiser::designText(p, r);
  }
}

// Prints a job's result as its command does (`events`: the job's, for an optimisation's history);
// false when the job has none.
bool printResult(const Args& a, const v1::Job& j, const std::vector<v1::JobEvent>& events) {
  switch (j.result().kind_case()) {
    case v1::JobResult::kAnalysis:
      printAnalysis(a, j.request().analysis().analysis(), proto::fromMessage(j.result().analysis()));
      return true;
    case v1::JobResult::kStudy:
      printStudy(a, server::toStudySpec(j.request().study()), fromResult(j.result().study()),
                 std::max(0.0, jobSeconds(j.started_unix_ms(), j.finished_unix_ms())));
      return true;
    case v1::JobResult::kForced: printForcedValues(a, j.result().forced()); return true;
    case v1::JobResult::kOptimisation: printOptimisation(a, j, events); return true;
    case v1::JobResult::KIND_NOT_SET: return false;
  }
  return false;
}

// The job's result as its command prints it, else (no result) the job itself.
void printJob(const Args& a, const v1::Job& j, const std::vector<v1::JobEvent>& events) {
  if (!a.flag("json")) printJobLine(j);
  if (printResult(a, j, events)) return;
  if (a.flag("json")) std::cout << jobJson(j).dump(2) << '\n';
}

// `job list`'s --state or --kind by its short name ("running", "study"; any case); UNSPECIFIED
// when the option is not given.
template <class Enum, class Parse>
Enum enumOption(const Args& a, const char* option, const std::string& prefix, Parse parse, const char* names) {
  if (!a.has(option)) return Enum{};
  const std::string text = a.text(option, "");
  if (const auto value = proto::parseEnumWord<Enum>(text, prefix, parse)) return *value;
  std::string field = "--";
  field.append(option);
  std::string shown = "'";
  shown.append(text).append("'");
  throw ValidationError(field, shown, field + " is " + names);
}

std::string requireId(const std::vector<std::string>& argv, const char* verb) {
  if (argv.size() < 2 || argv[1].rfind("--", 0) == 0)
    throw ValidationError("job " + std::string(verb), "(missing)", std::string("job ") + verb + " takes a job id");
  return argv[1];
}

// Jobs a command can start: the command (run with --server, detached).
int start(const std::vector<std::string>& argv) {
  static const std::map<std::string, CommandFunction> kinds = {
      {"optimise", runOptimise}, {"pareto", runPareto}, {"study", runStudy},     {"forced", runForced},   {"modes", runModes},       {"receptance", runReceptance},
      {"track", runTrack},       {"frf", runFrf},         {"spectra", runSpectra},   {"forces", runForces},
      {"creep", runCreep},       {"stationary", runStationary}, {"stability", runStability},
      {"hopf", runHopf},         {"identify", runIdentify}, {"calibrate", runCalibrate}, {"free-motion", runFreeMotion},
      {"campbell", runCampbell}, {"start-up", runStartUp}, {"bifurcation", runBifurcation}};
  return startJob(kinds, argv);
}

constexpr const char* kVerbs = "job takes start, watch, get, rerun, list, cancel or delete";

}  // namespace

int runJob(const std::vector<std::string>& argv) {
  if (argv.empty()) throw ValidationError("job", "(missing)", kVerbs);
  const std::string verb = argv[0];
  if (verb == "start") return start(argv);
  if (verb != "watch" && verb != "get" && verb != "rerun" && verb != "list" && verb != "cancel" && verb != "delete")
    throw ValidationError("job", "'" + verb + "'", kVerbs);
  const std::string id = verb == "list" ? "" : requireId(argv, verb.c_str());
  const std::vector<std::string> rest(argv.begin() + (verb == "list" ? 1 : 2), argv.end());
  std::set<std::string> names = remoteOptionNames();
  names.insert({"state", "kind", "owner", "page-size", "out-dir"});
  const Args a(rest, names, {"json"});
  if (!a.has("server")) throw ValidationError("--server", "(missing)", "job commands need --server HOST:PORT");
  for (const char* o : {"state", "kind", "owner", "page-size"})
    if (verb != "list" && a.has(o))
      throw ValidationError(std::string("--") + o, a.text(o, ""), std::string("--") + o + " applies to job list");
  if (a.has("out-dir") && verb != "get" && verb != "watch")
    throw ValidationError("--out-dir", a.text("out-dir", ""), "--out-dir applies to job get and job watch");
  RemoteClient client = RemoteClient::fromArgs(a);
  if (verb == "get") {
    v1::Job j = client.getJob(id);
    std::vector<v1::JobEvent> events;
    if (j.result().has_optimisation())  // its history: the events, all of them (the job is final)
      j = client.watch(id, [&](const v1::JobEvent& e) { events.push_back(e); }, false);
    printJob(a, j, events);
    return 0;
  }
  if (verb == "cancel" || verb == "rerun") {
    const v1::Job j = verb == "cancel" ? client.cancelJob(id) : client.rerunJob(id);
    if (a.flag("json")) std::cout << jobJson(j).dump(2) << '\n';
    else if (verb == "rerun") std::printf("%s\n", j.job_id().c_str());
    else printJobLine(j);
    return 0;
  }
  if (verb == "delete") {
    const v1::DeleteJobResponse d = client.deleteJob(id);
    if (a.flag("json"))
      std::cout << nlohmann::json{{"deleted", jobJson(d.job())}, {"events_deleted", d.events_deleted()}}.dump(2) << '\n';
    else
      std::printf("deleted %s (%s, %lld events)\n", id.c_str(), stateName(d.job().state()).c_str(),
                  static_cast<long long>(d.events_deleted()));
    return 0;
  }
  if (verb == "list") {
    v1::ListJobsRequest filter;
    filter.set_state(enumOption<v1::JobState>(a, "state", "JOB_STATE_", v1::JobState_Parse,
                                              "queued, running, succeeded, failed, cancelled or interrupted"));
    filter.set_kind(enumOption<v1::JobKind>(a, "kind", "JOB_KIND_", v1::JobKind_Parse, "study, optimisation, forced or analysis"));
    filter.set_owner(a.text("owner", ""));
    const int page_size = a.integer("page-size", 100);
    require(page_size >= 1 && page_size <= 500, "--page-size", page_size, "1 <= --page-size <= 500");
    nlohmann::json jobs = nlohmann::json::array();
    std::string token;
    do {  // every page
      const v1::ListJobsResponse page = client.listJobs(filter, page_size, token);
      for (const auto& j : page.jobs()) {
        if (a.flag("json")) jobs.push_back(jobJson(j));
        else printJobLine(j);
      }
      token = page.next_page_token();
    } while (!token.empty());
    if (a.flag("json")) std::cout << nlohmann::json{{"jobs", jobs}}.dump(2) << '\n';
    return 0;
  }
  // watch
  ProgressLine line("job " + id);
  std::vector<v1::JobEvent> events;
  const v1::Job j = client.watch(id, [&](const v1::JobEvent& e) {
    line.update(describeEvent(e));
    events.push_back(e);
  }, false);
  line.finish();
  printJob(a, j, events);
  return j.state() == v1::JOB_STATE_SUCCEEDED ? 0 : kExitJobFailed;
}

}  // namespace wheelset::cli
