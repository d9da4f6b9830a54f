#include "mpi_study.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <filesystem>
#include <fstream>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

namespace {

// How often a running MPI study is checked for its end and for a cancellation.
constexpr auto kPoll = std::chrono::milliseconds(50);
// After SIGTERM, the launcher and its ranks get this long before SIGKILL.
constexpr auto kTerminateGrace = std::chrono::seconds(3);
// Lines of the program's stderr quoted when it fails.
constexpr int kQuotedErrorBytes = 2000;

std::vector<std::string> programOptions(const optimiser::StudySpec& s, int threads, const std::string& dir) {
  std::vector<std::string> o = {"--case", dir + "/case.json"};
  for (const auto& v : s.variables)
    o.insert(o.end(), {"--variable", std::string(v.name).append("=").append(formatValue(v.lower)).append(":")
                                         .append(formatValue(v.upper)).append(":").append(std::to_string(v.levels))});
  std::string outputs;
  for (CaseOutput c : s.outputs) {
    if (!outputs.empty()) outputs += ',';
    outputs += info(c).name;
  }
  o.insert(o.end(), {"--outputs", outputs, "--design", std::string(optimiser::toString(s.design)), "--samples",
                     std::to_string(s.samples), "--seed-samples", std::to_string(s.seed), "--threads",
                     std::to_string(threads), "--out-dir", dir, "--json"});
  return o;
}

std::string tail(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string t = ss.str();
  return t.size() > static_cast<std::size_t>(kQuotedErrorBytes) ? t.substr(t.size() - kQuotedErrorBytes) : t;
}

}  // namespace

bool mpiCanRun(const optimiser::StudySpec& spec) { return spec.seed <= static_cast<std::uint64_t>(INT_MAX); }

optimiser::StudyResult runMpiStudy(const std::string& command, const optimiser::StudySpec& spec, int threads,
                                   const std::function<bool()>& cancelled) {
  std::string dir_template = (std::filesystem::temp_directory_path() / "wheelset_mpi_XXXXXX").string();
  if (!mkdtemp(dir_template.data())) throw std::runtime_error("cannot create a directory for the MPI study");
  const std::string dir = dir_template;
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{dir};
  std::ofstream(dir + "/case.json") << spec.base.toJson().dump();

  // /bin/sh runs the configured command with the options as "$@": no quoting of the options.
  std::string script = "exec ";  // built with append: g++ 12 warns falsely (-Wrestrict) on "literal" + std::string&&
  script.append(command).append(" \"$@\"");
  std::vector<std::string> args = {"/bin/sh", "-c", script, "wheelset-mpi-study"};
  for (auto& o : programOptions(spec, threads, dir)) args.push_back(std::move(o));
  ChildProcess child(std::move(args),
                     {{STDIN_FILENO, "/dev/null", O_RDONLY},
                      {STDOUT_FILENO, dir + "/out.json", O_WRONLY | O_CREAT | O_TRUNC},
                      {STDERR_FILENO, dir + "/err.txt", O_WRONLY | O_CREAT | O_TRUNC}},
                     "the MPI study command");
  std::optional<int> exited;
  while (!(exited = child.poll())) {
    if (!child.stopRequested() && cancelled()) child.requestStop(kTerminateGrace);
    child.escalate();
    std::this_thread::sleep_for(kPoll);
  }
  const int status = *exited;
  const bool stopped = child.stopRequested();
  optimiser::StudyResult result;
  if (stopped) return result;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string why = "the MPI study command failed (";
    why.append(ChildProcess::describe(status)).append("): ").append(tail(dir + "/err.txt"));
    throw std::runtime_error(why);
  }
  std::ifstream out(dir + "/out.json");
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
  const auto points = optimiser::studyPoints(spec);
  if (!j.is_object() || !j.contains("rows") || j["rows"].size() != points.size())
    throw std::runtime_error("the MPI study command printed no rows for the " + std::to_string(points.size()) +
                             " cases: " + tail(dir + "/err.txt"));
  result.rows.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const nlohmann::json& row = j["rows"][k];
    optimiser::StudyRow& r = result.rows[k];
    r.inputs = points[k];
    r.outcome.ok = !row.contains("error");
    if (!r.outcome.ok) {
      r.outcome.error = row["error"].get<std::string>();
      ++result.failed;
      continue;
    }
    for (CaseOutput c : spec.outputs) r.outcome.values[info(c).name] = row.at(info(c).name).get<double>();
  }
  return result;
}

}  // namespace wheelset::server
