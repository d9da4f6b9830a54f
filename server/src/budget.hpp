#pragma once
// The server's work budgets (case/work_estimate.hpp): every request is estimated from its
// translated case and options before any work, and refused with RESOURCE_EXHAUSTED (a
// BudgetError, statusOfCurrentException) when it is over the server's limits. Quick calls have
// their own, tighter limits (they run on RPC threads and their reply is one message); jobs have
// theirs (their results are stored and fetched in chunks).

#include "wheelset/case/work_estimate.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

/// A quick call's reply is one message: the 16 MiB limit less room for the rest of the reply.
inline constexpr double kMaxQuickResultBytes = 15.0 * (1 << 20);

struct ServerLimits {
  WorkLimits call;  // Evaluate, BatchEvaluate, the analysis RPCs
  WorkLimits job;   // StartStudy, StartOptimisation, StartForced, StartAnalysis, RerunJob
  /// Defaults for a 2-core, 24 GiB machine: a call at most 30 core-seconds, a job 2 core-hours,
  /// any request 4 GiB (two workers and two quick slots at once stay within 16 GiB), a job's
  /// result 512 MB (one SQLite value; fetched in chunks).
  static ServerLimits defaults();
  /// Each limit with the flag that sets it, for the messages.
  static ServerLimits fromFlags(double call_seconds, double job_seconds, double memory_mb, double job_result_mb);
};

/// The job's estimate from its (already validated) request.
WorkEstimate estimateJob(const v1::JobRequest& r);
/// Throws BudgetError when the job is over the job limits.
void checkJobBudget(const v1::JobRequest& r, const ServerLimits& limits);

}  // namespace wheelset::server
