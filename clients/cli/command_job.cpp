// wheelset job start KIND [options] | watch ID | get ID | list | cancel ID | delete ID: the server's jobs from
// the command line. `start` runs KIND's own command with --server and stops once its job is
// accepted; `watch` follows a job with a live progress line and prints its result.
#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <iostream>
#include <map>

#include "analysis_command.hpp"
#include "commands.hpp"
#include "progress_line.hpp"
#include "remote_client.hpp"
#include "report_message.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

nlohmann::json jobJson(const v1::Job& job) {
  std::string text;
  google::protobuf::util::JsonPrintOptions o;
  o.preserve_proto_field_names = true;
  (void)google::protobuf::util::MessageToJsonString(job, &text, o);
  return nlohmann::json::parse(text);
}

void printJobLine(const v1::Job& j) {
  std::printf("%s  %-13s %-10s %s\n", j.job_id().c_str(), v1::JobKind_Name(j.kind()).substr(9).c_str(),
              stateName(j.state()).c_str(), j.error_message().c_str());
}

std::string requireId(const std::vector<std::string>& argv, const char* verb) {
  if (argv.size() < 2 || argv[1].rfind("--", 0) == 0)
    throw ValidationError("job " + std::string(verb), "(missing)", std::string("job ") + verb + " takes a job id");
  return argv[1];
}

// Jobs a command can start: the command (run with --server, detached).
int start(const std::vector<std::string>& argv) {
  static const std::map<std::string, int (*)(const std::vector<std::string>&)> kinds = {
      {"optimise", runOptimise}, {"study", runStudy},     {"forced", runForced},   {"modes", runModes},       {"receptance", runReceptance},
      {"track", runTrack},       {"frf", runFrf},         {"spectra", runSpectra},   {"forces", runForces},
      {"creep", runCreep},       {"stationary", runStationary}, {"stability", runStability},
      {"hopf", runHopf},         {"identify", runIdentify}, {"calibrate", runCalibrate}, {"free-motion", runFreeMotion}};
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

}  // namespace

int runJob(const std::vector<std::string>& argv) {
  if (argv.empty()) throw ValidationError("job", "(missing)", "job takes start, watch, get, list, cancel or delete");
  const std::string verb = argv[0];
  if (verb == "start") return start(argv);
  const std::string id = verb == "list" ? "" : requireId(argv, verb.c_str());
  const std::vector<std::string> rest(argv.begin() + (verb == "list" ? 1 : 2), argv.end());
  const Args a(rest, {"server", "token", "state", "page-size", "out-dir"}, {"json"});
  if (!a.has("server")) throw ValidationError("--server", "(missing)", "job commands need --server HOST:PORT");
  RemoteClient client = RemoteClient::fromArgs(a);
  if (verb == "get" || verb == "cancel") {
    const v1::Job j = verb == "get" ? client.getJob(id) : client.cancelJob(id);
    if (a.flag("json")) std::cout << jobJson(j).dump(2) << '\n';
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
      if (!v1::JobState_Parse(upper, &state))
        throw ValidationError("--state", "'" + a.text("state", "") + "'",
                              "--state is queued, running, succeeded, failed, cancelled or interrupted");
    }
    nlohmann::json jobs = nlohmann::json::array();
    std::string token;
    do {  // every page
      const v1::ListJobsResponse page = client.listJobs(state, a.integer("page-size", 100), token);
      for (const auto& j : page.jobs()) {
        if (a.flag("json")) jobs.push_back(jobJson(j));
        else printJobLine(j);
      }
      token = page.next_page_token();
    } while (!token.empty());
    if (a.flag("json")) std::cout << nlohmann::json{{"jobs", jobs}}.dump(2) << '\n';
    return 0;
  }
  if (verb == "watch") {
    ProgressLine line("job " + id);
    const v1::Job j = client.watch(id, [&](const v1::JobEvent& e) { line.update(describeEvent(e)); }, false);
    line.finish();
    nlohmann::json out = jobJson(j);
    if (j.result().has_analysis()) {
      // An analysis job prints and writes what its command would have.
      AnalysisReport r = proto::fromMessage(j.result().analysis());
      writeTables(a, r);
      out = r.summary;
    }
    if (a.flag("json")) std::cout << out.dump(2) << '\n';
    else printJobLine(j);
    return j.state() == v1::JOB_STATE_SUCCEEDED ? 0 : kExitJobFailed;
  }
  throw ValidationError("job", "'" + verb + "'", "job takes start, watch, get, list, cancel or delete");
}

}  // namespace wheelset::cli
