#pragma once
// What a job's exception means for its outcome: its class (job_frame.hpp) and the message the
// job is FAILED with. One place for the worker, which sends it in its failure frame, and for the
// jobs the server runs itself (MPI studies).

#include <cstdint>
#include <string>

#include "job_frame.hpp"

namespace wheelset::server {

/// Inside a catch block: the current exception's class and message. `memory_limit_bytes` (the
/// worker's limit, 0 = none) is named in the message of a std::bad_alloc.
Failure currentJobFailure(std::uint64_t memory_limit_bytes = 0);

/// "out of memory: the job needed more than its limit of N MB".
std::string outOfMemoryMessage(std::uint64_t memory_limit_bytes);

}  // namespace wheelset::server
