#pragma once
// The inside of a job worker process (wheelset-job-worker, wheelset-optimise-worker): started by
// the server (worker_process.hpp) with
//   <worker> --memory-limit-bytes N --threads T --parent-pid P
// it dies with the server (PR_SET_PDEATHSIG), limits its address space to N (RLIMIT_AS: a
// std::bad_alloc is then the job's "out of memory"), reads the request and the evaluation-cache
// entries from stdin (job_frame.hpp), runs the job under a CancellationToken that a SIGTERM
// cancels (a signal thread), writes its events as they come and then the result or the failure
// to stdout, and exits 0. Any other exit is a crash, reported by the server.
//
// Test hook: the environment variable WHEELSET_WORKER_TEST_HOOK makes every job of the worker
// "abort" (SIGABRT after reading the request) or "allocate" (64 MB blocks, never touched, until
// the memory limit refuses one); used by tests/e2e/server_workers.py only.

#include <functional>

#include "job_runner.hpp"

namespace wheelset::server {

using WorkerBody = std::function<v1::JobResult(const v1::JobRequest&, const JobContext&)>;

/// The worker's main(); `name` for its messages on stderr.
int workerMain(int argc, char** argv, const char* name, const WorkerBody& body);

}  // namespace wheelset::server
