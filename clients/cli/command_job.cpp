// wheelset job start KIND [options] | watch ID | get ID | rerun ID | list | cancel ID | delete ID:
// the server's jobs from the command line. `start` runs KIND's own command with --server and stops
// once its job is accepted; `watch` follows a job with a live progress line; `watch` and `get`
// print a finished job's result as its command does (the same printers, the same JSON, the same
// files into --out-dir). Users see jobs in words (succeeded, optimisation), never enum names.
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>

#include "analysis_command.hpp"
#include "commands.hpp"
#include "identification_output.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "remote_design.hpp"
#include "design_message.hpp"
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

constexpr double kMillisecondsPerSecond = 1000.0;

double nowUnixMs() {
  return static_cast<double>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count());
}

// "2026-12-17 06:50:12 UTC"; "" for 0 (not yet).
std::string utcTime(std::int64_t unix_ms) {
  if (unix_ms <= 0) return "";
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// Seconds between two instants in milliseconds (to `now` while the second is 0); -1 before the first.
double seconds(std::int64_t from_ms, std::int64_t to_ms) {
  if (from_ms <= 0) return -1;
  return ((to_ms > 0 ? static_cast<double>(to_ms) : nowUnixMs()) - static_cast<double>(from_ms)) / kMillisecondsPerSecond;
}

// "0.35 s", "12.4 s", "3 min 05 s", "2 h 03 min".
std::string humanDuration(double s) {
  char buf[48];
  if (s < 1) std::snprintf(buf, sizeof buf, "%.2f s", std::max(0.0, s));
  else if (s < 60) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  return buf;
}

// When it was created, how long it waited and ran (or has been waiting or running so far).
std::string jobTimes(const v1::Job& j) {
  std::string t = "created " + utcTime(j.created_unix_ms());
  if (j.started_unix_ms() <= 0) {
    if (j.finished_unix_ms() <= 0) t += ", waiting for " + humanDuration(seconds(j.created_unix_ms(), 0));
    return t;
  }
  t += ", waited " + humanDuration(seconds(j.created_unix_ms(), j.started_unix_ms()));
  t += j.finished_unix_ms() > 0 ? ", ran " : ", running for ";
  return t + humanDuration(seconds(j.started_unix_ms(), j.finished_unix_ms()));
}

// A job as users read it: words for its kind and state, times in UTC and durations in seconds
// (null when not yet), without its request and result.
nlohmann::json jobJson(const v1::Job& j) {
  const auto time = [](std::int64_t ms) { return ms > 0 ? nlohmann::json(utcTime(ms)) : nlohmann::json(nullptr); };
  const auto span = [](double s) { return s >= 0 ? nlohmann::json(s) : nlohmann::json(nullptr); };
  nlohmann::json o = {{"job_id", j.job_id()},
                      {"kind", kindName(j.kind())},
                      {"state", stateName(j.state())},
                      {"error_message", j.error_message()},
                      {"created", time(j.created_unix_ms())},
                      {"started", time(j.started_unix_ms())},
                      {"finished", time(j.finished_unix_ms())},
                      {"created_unix_ms", j.created_unix_ms()},
                      {"started_unix_ms", j.started_unix_ms()},
                      {"finished_unix_ms", j.finished_unix_ms()},
                      {"waited_s", span(seconds(j.created_unix_ms(), j.started_unix_ms() > 0 ? j.started_unix_ms()
                                                                                                : j.finished_unix_ms()))},
                      {"ran_s", span(seconds(j.started_unix_ms(), j.finished_unix_ms()))},
                      {"last_sequence", j.last_sequence()},
                      {"rerun_of", j.rerun_of()},
                      {"model_version", j.model_version()},
                      {"result_bytes", j.result_bytes()}};
  if (j.request().has_analysis()) o["analysis"] = j.request().analysis().analysis();
  return o;
}

void printJobLine(const v1::Job& j) {
  std::string kind = kindName(j.kind());
  if (j.request().has_analysis()) kind += " " + j.request().analysis().analysis();
  std::printf("%s  %-22s %-11s %s%s%s\n", j.job_id().c_str(), kind.c_str(), stateName(j.state()).c_str(),
              jobTimes(j).c_str(), j.rerun_of().empty() ? "" : (", rerun of " + j.rerun_of()).c_str(),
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
                std::max(0.0, seconds(j.started_unix_ms(), j.finished_unix_ms())));
    return;
  }
  const optimiser::DesignProblem p = server::toDesignProblem(j.request().optimisation());
  std::vector<optimiser::NlpProgress> history;
  for (const v1::JobEvent& e : events)
    if (e.iteration() > 0 || e.start() > 0 || !e.current_point().empty()) history.push_back(toProgress(e, p));
  const optimiser::DesignResult r = fromResult(j.result().optimisation(), std::move(history));
  if (a.flag("json")) {
    nlohmann::json out = optimiser::designJson(p, r);
    out["wall_time_s"] = std::max(0.0, seconds(j.started_unix_ms(), j.finished_unix_ms()));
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
                 std::max(0.0, seconds(j.started_unix_ms(), j.finished_unix_ms())));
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

std::string requireId(const std::vector<std::string>& argv, const char* verb) {
  if (argv.size() < 2 || argv[1].rfind("--", 0) == 0)
    throw ValidationError("job " + std::string(verb), "(missing)", std::string("job ") + verb + " takes a job id");
  return argv[1];
}

// Jobs a command can start: the command (run with --server, detached).
int start(const std::vector<std::string>& argv) {
  static const std::map<std::string, int (*)(const std::vector<std::string>&)> kinds = {
      {"optimise", runOptimise}, {"pareto", runPareto}, {"study", runStudy},     {"forced", runForced},   {"modes", runModes},       {"receptance", runReceptance},
      {"track", runTrack},       {"frf", runFrf},         {"spectra", runSpectra},   {"forces", runForces},
      {"creep", runCreep},       {"stationary", runStationary}, {"stability", runStability},
      {"hopf", runHopf},         {"identify", runIdentify}, {"calibrate", runCalibrate}, {"free-motion", runFreeMotion},
      {"campbell", runCampbell}, {"start-up", runStartUp}, {"bifurcation", runBifurcation}};
  std::string list;
  for (const auto& [k, f] : kinds) list += (list.empty() ? "" : ", ") + k;
  if (argv.size() < 2) throw ValidationError("job start", "(missing)", "job start takes a kind: " + list);
  const auto it = kinds.find(argv[1]);
  if (it == kinds.end())
    throw ValidationError("job start", "'" + argv[1] + "'",
                          "a kind the server runs as a job: " + list);
  std::vector<std::string> rest(argv.begin() + 2, argv.end());
  bool json = false;
  for (const auto& x : rest) json = json || x == "--json";
  setDetachJobs(true);
  try {
    it->second(rest);
  } catch (const JobDetached& d) {
    if (json) std::cout << jobJson(d.job).dump(2) << '\n';
    else std::printf("%s\n", d.job.job_id().c_str());
    return 0;
  }
  throw RemoteError(1, "the command finished without starting a job");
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
  const Args a(rest, {"server", "token", "state", "page-size", "out-dir"}, {"json"});
  if (!a.has("server")) throw ValidationError("--server", "(missing)", "job commands need --server HOST:PORT");
  for (const char* o : {"state", "page-size"})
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
    v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
    if (a.has("state")) {
      const std::string s = "JOB_STATE_" + a.text("state", "");
      std::string upper;
      for (char c : s) upper += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (!v1::JobState_Parse(upper, &state) || state == v1::JOB_STATE_UNSPECIFIED)
        throw ValidationError("--state", "'" + a.text("state", "") + "'",
                              "--state is queued, running, succeeded, failed, cancelled or interrupted");
    }
    const int page_size = a.integer("page-size", 100);
    require(page_size >= 1 && page_size <= 500, "--page-size", page_size, "1 <= --page-size <= 500");
    nlohmann::json jobs = nlohmann::json::array();
    std::string token;
    do {  // every page
      const v1::ListJobsResponse page = client.listJobs(state, page_size, token);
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
