#pragma once
// A design study handed to MPI (wheelset-mpi-study) through a launch command configured on the
// server (--mpi-study CMD, e.g. "mpirun -np 8 --hostfile hosts build/clients/mpi/wheelset-mpi-study"):
// the spec becomes the MPI program's options (the base case as a --case file), the program runs
// in a temporary directory in its own process group, and its JSON rows come back as the result.
// The rows are the program's, which equal the in-process study's (tests/e2e/mpi_study.py).

#include <functional>
#include <string>

#include "wheelset/optimiser/design_study.hpp"

namespace wheelset::server {

/// False when the spec cannot travel as the program's options (a Latin-hypercube seed beyond
/// the command line's integer range): the study then runs in the server's process.
bool mpiCanRun(const optimiser::StudySpec& spec);

/// Runs the study by `command` followed by the options; `threads` OpenMP threads per rank.
/// `cancelled` is polled; on true the launcher's process group gets SIGTERM (SIGKILL after a
/// grace period) and the rows are empty. std::runtime_error with the program's last stderr lines
/// when it fails.
optimiser::StudyResult runMpiStudy(const std::string& command, const optimiser::StudySpec& spec, int threads,
                                   const std::function<bool()>& cancelled);

}  // namespace wheelset::server
