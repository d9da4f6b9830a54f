// wheelset server-info: what a server is (GetModelInfo) beside what this client is, so that a user
// sees whether the server's results are those the local route would give (the same model).
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "remote_client.hpp"
#include "wheelset/case/version.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

namespace {

constexpr double kBytesPerMiB = 1024.0 * 1024.0;

nlohmann::json limitsJson(const v1::WorkLimits& l) {
  return {{"max_call_cpu_seconds", l.max_call_cpu_seconds()},
          {"max_job_cpu_seconds", l.max_job_cpu_seconds()},
          {"max_request_memory_bytes", l.max_request_memory_bytes()},
          {"max_call_result_bytes", l.max_call_result_bytes()},
          {"max_job_result_bytes", l.max_job_result_bytes()}};
}

}  // namespace

std::string serverInfoUsage() {
  return "wheelset server-info --server HOST:PORT [--tls-ca FILE] [--token-file FILE] [--json]\n"
         "Asks a wheelset-server what it is (GetModelInfo; any role may) and prints it beside this client:\n"
         "the server's version, git revision, model version and libraries, its work budgets (a request\n"
         "estimated over one is refused before any work), its number of named outputs, and whether its\n"
         "model version is this client's (then a --server run gives the local run's results).\n"
         "options:\n"
         "  --server HOST:PORT     the server (required)\n"
         "  --tls-ca FILE          TLS, trusting the CA certificate(s) of FILE (--tls-cert FILE --tls-key FILE\n"
         "                         for mutual TLS, --tls-server-name NAME to check another name)\n"
         "  --token-file FILE      the user's token, its first line (default $WHEELSET_TOKEN_FILE)\n"
         "  --json                 print {server: {server_version, project_version, git_revision, model_version,\n"
         "                         libraries, limits, outputs}, client: {version, git_revision, model_version},\n"
         "                         same_model} on stdout\n"
         "exit codes:\n"
         "  0  success (whether or not the models are the same: see same_model)\n"
         "  2  invalid input: an unknown option, no --server, an unreadable token file\n"
         "  4  server unavailable (or refusing the connection: TLS, a bad token)\n"
         "example:\n"
         "  wheelset server-info --server 127.0.0.1:50051 --json\n";
}

int runServerInfo(const std::vector<std::string>& argv) {
  const Args a(argv, remoteOptionNames(), {"json"});
  if (!a.has("server")) throw ValidationError("--server", "(missing)", "server-info needs --server HOST:PORT");
  const v1::GetModelInfoResponse info = RemoteClient::fromArgs(a).modelInfo();
  const bool same_model = info.model_version() == modelVersion();
  if (a.flag("json")) {
    nlohmann::json libraries = nlohmann::json::object();
    for (const auto& [name, version] : info.library_versions()) libraries[name] = version;
    const nlohmann::json out = {
        {"server",
         {{"server_version", info.server_version()}, {"project_version", info.project_version()},
          {"git_revision", info.git_revision()}, {"model_version", info.model_version()},
          {"libraries", libraries}, {"limits", limitsJson(info.limits())}, {"outputs", info.outputs_size()}}},
        {"client", {{"version", projectVersion()}, {"git_revision", gitRevision()}, {"model_version", modelVersion()}}},
        {"same_model", same_model}};
    std::cout << out.dump(2) << '\n';
    return 0;
  }
  std::printf("server: %s at %s\n", info.server_version().c_str(), a.text("server", "").c_str());
  std::printf("git revision: %s\n", info.git_revision().c_str());
  std::printf("model: %s (%s)\n", info.model_version().c_str(),
              same_model ? "this client's: a --server run gives the local results"
                         : ("this client has " + modelVersion() + ": results may differ").c_str());
  const std::map<std::string, std::string> sorted(info.library_versions().begin(), info.library_versions().end());
  std::string libraries;
  for (const auto& [name, version] : sorted) libraries += (libraries.empty() ? "" : ", ") + name + " " + version;
  std::printf("libraries: %s\n", libraries.c_str());
  const v1::WorkLimits& l = info.limits();
  std::printf("work budgets: a quick call %g core-s, a job %g core-s, a request's memory %g MiB, a quick call's\n"
              "  reply %g MiB, a job's result %g MiB\n",
              l.max_call_cpu_seconds(), l.max_job_cpu_seconds(), l.max_request_memory_bytes() / kBytesPerMiB,
              l.max_call_result_bytes() / kBytesPerMiB, l.max_job_result_bytes() / kBytesPerMiB);
  std::printf("named outputs: %d (wheelset outputs lists them)\n", info.outputs_size());
  return 0;
}

}  // namespace wheelset::cli
