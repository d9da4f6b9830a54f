// wheelset compare: every named output of two or more cases side by side, with the differences
// to the first case and the case fields that differ. Locally through evaluateBatch, with
// --server through the server's BatchEvaluate; both feed the one comparison builder and
// renderer (optimiser/case_comparison*.hpp), so both print the same text, JSON and CSV.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "case_options.hpp"
#include "commands.hpp"
#include "local_budget.hpp"
#include "remote_client.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/case_comparison.hpp"
#include "wheelset/optimiser/case_comparison_report.hpp"
#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::cli {

namespace {

constexpr std::size_t kMinCases = 2;
// Some case has no output at all: the comparison is printed, but it is not the one asked for.
constexpr int kExitEvaluationFailed = 3;

std::vector<CaseOutput> outputsFromArgs(const Args& a) {
  std::vector<CaseOutput> outputs;
  if (a.has("outputs")) {
    std::stringstream list(a.text("outputs", ""));
    std::set<CaseOutput> seen;
    for (std::string name; std::getline(list, name, ',');) {
      const CaseOutput o = parseCaseOutput(name, "--outputs");
      if (!seen.insert(o).second) throw ValidationError("--outputs", "'" + name + "'", "--outputs names each output once");
      outputs.push_back(o);
    }
  } else {
    for (const CaseOutputInfo& i : caseOutputs()) outputs.push_back(i.output);
  }
  if (a.flag("no-time"))
    outputs.erase(std::remove_if(outputs.begin(), outputs.end(), optimiser::isTimeDomain), outputs.end());
  if (outputs.empty())
    throw ValidationError("--outputs", "'" + a.text("outputs", "") + "'",
                          "--outputs names at least one output (--no-time leaves out the *_time_* ones)");
  return outputs;
}

std::vector<std::string> labelsFromArgs(const Args& a, const std::vector<std::string>& files) {
  std::vector<std::string> labels = a.values("label");
  if (labels.empty()) {
    for (const std::string& f : files) labels.push_back(std::filesystem::path(f).stem().string());
  } else if (labels.size() != files.size()) {
    throw ValidationError("--label", std::to_string(labels.size()) + " given",
                          "one --label per --case, in the same order (" + std::to_string(files.size()) +
                              " --case), or none (the file stems)");
  }
  std::set<std::string> seen;
  for (const std::string& l : labels) {
    if (l.empty()) throw ValidationError("--label", "''", "a label is not empty");
    if (!seen.insert(l).second)
      throw ValidationError("--label", "'" + l + "'",
                            "every case has its own label (two --case files with the same stem need --label)");
  }
  return labels;
}

// A case file's bad field, named with the file it is in (compare has no option that sets it).
AnalysisCase loadValidCase(const std::string& path) {
  try {
    AnalysisCase c = loadCaseFile(path);
    c.validate();
    return c;
  } catch (const ValidationError& e) {
    if (e.field().rfind("case.", 0) != 0) throw;  // the file itself: --case names it
    throw e.renamed("--case " + path + " (" + e.field() + ")");
  }
}

// The server's BatchEvaluate as the comparison's batch evaluator: its results as outcomes. The
// first call carries every case in --case order: a refusal naming "cases[k]" (a budget's field)
// names the file as the local run does.
optimiser::CaseBatchEvaluator serverEvaluator(RemoteClient& client, const std::vector<std::string>& files) {
  return [&client, &files](const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs) {
    v1::BatchEvaluateResponse reply;
    try {
      reply = client.batchEvaluate(cases, outputs);
    } catch (const RemoteError& e) {
      if (cases.size() != files.size()) throw;
      std::string message = e.what();
      for (std::size_t k = 0; k < files.size(); ++k) {
        const std::string from = "cases[" + std::to_string(k) + "]", to = "case[" + files[k] + "]";
        for (std::size_t at = message.find(from); at != std::string::npos; at = message.find(from, at + to.size()))
          message.replace(at, from.size(), to);
      }
      throw RemoteError(e.exitCode(), message);
    }
    std::vector<optimiser::CaseOutcome> out(cases.size());
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const v1::CaseResult& r = reply.results(static_cast<int>(k));
      out[k].ok = r.ok();
      out[k].error = r.error();
      for (const auto& [name, value] : r.values()) out[k].values[name] = value;
    }
    return out;
  };
}

}  // namespace

std::string compareUsage() {
  // The output names, wrapped at kHelpWidth.
  constexpr std::size_t kHelpWidth = 100;
  std::string outputs = "  ", line;
  for (const CaseOutputInfo& o : caseOutputs()) {
    const std::string item = std::string(o.name) + ",";
    if (!line.empty() && line.size() + 1 + item.size() > kHelpWidth - 2) {
      outputs += line + "\n  ";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + item;
  }
  outputs += line.substr(0, line.size() - 1);  // no comma after the last
  return "wheelset compare --case A.json --case B.json [--case C.json ...] [--label NAME ...] [--outputs A,B,...]\n"
         "                 [--no-time] [--threads N] [--out FILE.csv] [--json] [--server HOST:PORT]\n"
         "Evaluates every named output of each case and prints them side by side, with each case's\n"
         "difference to the first case (absolute, and in % of the first case's magnitude) and the case\n"
         "fields that differ between the cases (a diff of their JSON); an output a case cannot compute\n"
         "(e.g. the rebound frequency of an overdamped mode) shows as n/a with the reason. --out writes\n"
         "the same table as CSV; --json prints it as one JSON document.\n"
         "compare options:\n"
         "  --case FILE            an analysis case as JSON (the \"case\" of any result's JSON; repeatable, at\n"
         "                         least 2; the first is the reference)\n"
         "  --label NAME           the cases' names in the table, one per --case in order (repeatable;\n"
         "                         default: each file's stem, e.g. A for A.json)\n"
         "  --outputs A,B,...      the outputs compared, in this order (default: all " +
         std::to_string(caseOutputs().size()) + ")\n"
         "  --no-time              leave out the time-domain outputs (*_time_*: an RK4 integration of the\n"
         "                         case's duration_s each, the costly part; default: included)\n"
         "  --threads N            OpenMP threads of the local run (default 0: all cores; not with --server)\n"
         "  --out FILE.csv         also write the table as CSV: one row per output; its unit; each case's\n"
         "                         value, difference and difference in %; the n/a reasons (default: none)\n"
         "  --json                 print the comparison as JSON on stdout\n"
         "output names (units and meanings: `wheelset outputs`):\n" + outputs + "\n"
         "server options:\n"
         "  --server HOST:PORT     evaluate on wheelset-server (BatchEvaluate, within its call budget): the\n"
         "                         same text, JSON and CSV as the local run (default: run here)\n"
         "  --tls-ca FILE          connect over TLS, trusting the CA certificates (PEM) of FILE\n"
         "  --tls-cert FILE --tls-key FILE  this client's certificate and key (PEM), for a server that\n"
         "                         requires one (mutual TLS: the certificate's common name is your user)\n"
         "  --tls-server-name NAME the name the server's certificate must carry (default the HOST)\n"
         "  --token-file FILE      a file whose first line is your token (default $WHEELSET_TOKEN_FILE)\n"
         "exit codes:\n"
         "  0  success (n/a outputs are part of the result)\n"
         "  1  internal error\n"
         "  2  invalid input: a missing or unreadable --case, fewer than 2, a bad field in a case file (named\n"
         "     with its file), an unknown output name, labels not one per case or repeated; work over this\n"
         "     machine's (or the server's) budget\n"
         "  3  evaluation failed: some case has no output at all (e.g. no stationary regime at its operating\n"
         "     point); the table is still printed and written\n"
         "  4  with --server: the server is unavailable or busy\n"
         "example (a case file is the \"case\" object of any command's --json output):\n"
         "  wheelset compare --case reference.json --case soft_guidance.json --no-time --out compare.csv\n";
}

int runCompare(const std::vector<std::string>& argv) {
  std::set<std::string> options = {"case", "label", "outputs", "threads", "out"};
  for (const auto& o : remoteOptionNames()) options.insert(o);
  const Args a(argv, options, {"json", "no-time"}, {"case", "label"});
  const std::vector<std::string> files = a.values("case");
  if (files.size() < kMinCases)
    throw ValidationError("--case", std::to_string(files.size()) + (files.size() == 1 ? " file" : " files"),
                          "compare takes at least 2 --case files (the first is the reference)");
  const std::vector<std::string> labels = labelsFromArgs(a, files);
  const std::vector<CaseOutput> outputs = outputsFromArgs(a);
  const int threads = a.integer("threads", 0);
  require(threads >= 0, "--threads", threads, "--threads >= 0 (0: all cores)");
  if (a.has("server") && a.has("threads"))
    throw ValidationError("--threads", a.text("threads", ""),
                          "--threads sets the local run's threads (a server's BatchEvaluate runs on its own)");
  std::vector<AnalysisCase> cases;
  for (const std::string& f : files) cases.push_back(loadValidCase(f));

  std::unique_ptr<RemoteClient> remote;
  optimiser::CaseBatchEvaluator evaluate;
  if (a.has("server")) {
    remote = std::make_unique<RemoteClient>(RemoteClient::fromArgs(a));
    evaluate = serverEvaluator(*remote, files);
  } else {
    WorkEstimate budget;
    for (std::size_t k = 0; k < cases.size(); ++k)
      budget = then(budget, estimateEvaluation(cases[k], outputs, "case[" + files[k] + "]"));
    checkLocalBudget(budget, "this comparison");
    evaluate = optimiser::localBatchEvaluator(threads);
  }
  const optimiser::CaseComparison c = optimiser::compareCases(cases, labels, outputs, evaluate);

  AnalysisReport r = optimiser::comparisonReport(c);
  for (std::size_t k = 0; k < files.size(); ++k) r.summary["cases"][k]["file"] = files[k];
  if (a.has("out")) {
    const std::string path = a.text("out", "");
    std::ofstream f(path);
    if (f) writeCsv(f, r.tables.front());
    if (!f) throw ValidationError("--out", "'" + path + "'", "the output file is writable");
    r.summary["csv"] = path;
  }
  if (a.flag("json")) std::cout << r.summary.dump(2) << '\n';
  else optimiser::writeComparisonText(std::cout, c);
  int status = 0;
  for (std::size_t k = 0; k < c.cases.size(); ++k) {
    if (c.evaluated(k)) continue;
    std::cerr << "error: case " << c.labels[k] << " (" << files[k] << ") could not be evaluated: "
              << c.cell(k, 0).error << '\n';
    status = kExitEvaluationFailed;
  }
  return status;
}

}  // namespace wheelset::cli
