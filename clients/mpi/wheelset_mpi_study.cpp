// wheelset-mpi-study: `wheelset study` on MPI ranks. Every rank parses the same options and
// builds the same list of cases; rank r evaluates the cases k with k mod size = r (OpenMP
// threads inside the rank), and rank 0 gathers the outcomes in case order and writes the same
// CSV and JSON as the single-process `wheelset study` (doubles travel as JSON in their shortest
// round-trip form, so the gathered values are bit-identical).
//   mpirun -np N build/clients/mpi/wheelset-mpi-study --variable NAME=LO:HI:LEVELS ... [study options]
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "common.hpp"
#include "study_options.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/numerics/allocator_tuning.hpp"
#include "wheelset/case/version.hpp"

namespace {

using namespace wheelset;

// The outcomes a rank computed, as JSON text: [[index into cases, ok, error, {values}], ...].
std::string evaluateShare(const optimiser::StudySpec& s, const std::vector<AnalysisCase>& cases, int rank, int size) {
  std::vector<AnalysisCase> mine;
  std::vector<std::size_t> index;
  for (std::size_t j = static_cast<std::size_t>(rank); j < cases.size(); j += static_cast<std::size_t>(size)) {
    mine.push_back(cases[j]);
    index.push_back(j);
  }
  const auto outcomes = optimiser::evaluateBatch(mine, s.outputs, s.threads);
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < mine.size(); ++i)
    out.push_back({index[i], outcomes[i].ok, outcomes[i].error, outcomes[i].values});
  return out.dump();
}

// Gathers every rank's text on rank 0.
std::vector<std::string> gatherText(const std::string& text, int rank, int size) {
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(static_cast<std::size_t>(size));
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<std::size_t>(size), 0);
  int total = 0;
  for (int r = 0; r < size; ++r) offsets[static_cast<std::size_t>(r)] = total, total += lengths[static_cast<std::size_t>(r)];
  std::string all(rank == 0 ? static_cast<std::size_t>(total) : 0, '\0');
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> parts;
  if (rank == 0)
    for (int r = 0; r < size; ++r)
      parts.push_back(all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                 static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)])));
  return parts;
}

int run(int argc, char** argv, int rank, int size) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& x : args)
    if (x == "--help" || x == "-h") {
      if (rank == 0)
        std::cout << "mpirun -np N wheelset-mpi-study --variable NAME=LO:HI[:LEVELS] ... [--outputs A,B] [--design grid|lhs]\n"
                     "  [--samples N] [--seed-samples N] [--threads N per rank] [case options] [--out-dir DIR] [--json]\n"
                     "  the cases of a `wheelset study` split over the ranks, gathered on rank 0 (same CSV and JSON)\n";
      return 0;
    }
  const auto start = std::chrono::steady_clock::now();
  const cli::Args a(args, cli::studyOptionNames(), cli::studyFlagNames(), {"variable"});
  const optimiser::StudySpec s = cli::studySpecFromArgs(a);
  const auto points = optimiser::studyPoints(s);
  const optimiser::StudyExpansion x = optimiser::expandStudy(s, points);  // the same on every rank
  const std::vector<std::string> parts = gatherText(evaluateShare(s, x.cases, rank, size), rank, size);
  if (rank != 0) return 0;
  std::vector<optimiser::CaseOutcome> evaluated(x.cases.size());
  for (const auto& part : parts)
    for (const auto& item : nlohmann::json::parse(part)) {
      optimiser::CaseOutcome& o = evaluated.at(item[0].get<std::size_t>());
      o.ok = item[1].get<bool>();
      o.error = item[2].get<std::string>();
      o.values = item[3].get<std::map<std::string, double>>();
    }
  const optimiser::StudyResult r = optimiser::studyResult(points, x.inRowOrder(std::move(evaluated)));
  const std::string path = cli::outputFile(a, "study.csv");
  optimiser::writeStudyCsv(path, s, r);
  nlohmann::json j = cli::studyJson(s, r, path);
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  j["ranks"] = size;
  j["threads"] = optimiser::resolveThreads(s.threads);
  if (a.flag("json")) std::cout << j.dump(2) << '\n';
  else std::printf("MPI study (%s): %zu cases on %d ranks x %d threads, %d failed, %.2f s -> %s\n",
                   optimiser::toString(s.design).data(), r.rows.size(), size, optimiser::resolveThreads(s.threads),
                   r.failed, j["wall_time_s"].get<double>(), path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--version") {  // before MPI_Init: no mpirun needed
    std::cout << versionText("wheelset-mpi-study",
                             {{"Open MPI", std::to_string(OMPI_MAJOR_VERSION) + "." + std::to_string(OMPI_MINOR_VERSION) + "." +
                                               std::to_string(OMPI_RELEASE_VERSION)}});
    return 0;
  }
  wheelset::tuneAllocatorForLargeResults();  // large results reuse their pages (allocator_tuning.hpp)
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int code = 0;
  try {
    code = run(argc, argv, rank, size);
  } catch (const ValidationError& e) {
    // Every rank parses the same options: each sees the same error; rank 0 reports it.
    if (rank == 0) std::cerr << "error: " << e.what() << '\n';
    code = 2;
  } catch (const std::exception& e) {
    std::cerr << "rank " << rank << ": internal error: " << e.what() << '\n';
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
