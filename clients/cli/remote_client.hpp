#pragma once
// The `wheelset` program's client of wheelset-server (--server HOST:PORT): the quick analyses as
// unary calls, long work as jobs watched to the end. Errors carry the exit code scripts rely on:
// 2 invalid input, 3 job failed or cancelled, 4 server unavailable (1: anything else).

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "args.hpp"
#include "remote_tls.hpp"
#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/v1/wheelset.grpc.pb.h"

namespace wheelset::cli {

inline constexpr int kExitInvalidInput = 2;
inline constexpr int kExitJobFailed = 3;
inline constexpr int kExitServerUnavailable = 4;

class RemoteError : public std::runtime_error {
 public:
  RemoteError(int exit_code, const std::string& message) : std::runtime_error(message), exit_code_(exit_code) {}
  int exitCode() const { return exit_code_; }

 private:
  int exit_code_;
};

/// `wheelset job start KIND ...`: the command starts its job on the server and stops there
/// (JobDetached carries the job to print) instead of watching it.
void setDetachJobs(bool detach);
bool detachJobs();
struct JobDetached {
  v1::Job job;
};

/// --server and --token-file (default $WHEELSET_TOKEN_FILE): options every command accepts.
std::set<std::string> remoteOptionNames();
/// A token file's first line, trimmed; RemoteError(2) naming the file when it cannot be read or
/// that line is empty. (Tokens never go on the command line, where `ps` shows them.)
std::string readTokenFile(const std::string& path);

class RemoteClient {
 public:
  /// address HOST:PORT; token "" for none; `tls` TLS towards the server (default plaintext).
  RemoteClient(const std::string& address, const std::string& token, const ClientTls& tls = {});
  /// From --server / --token-file / --tls-ca, --tls-cert, --tls-key, --tls-server-name.
  static RemoteClient fromArgs(const Args& a);

  /// One analysis of one case: a unary call, or (isLongAnalysis) a job watched to the end.
  /// A job's events (its progress) go to `on_event`.
  AnalysisReport analyse(AnalysisKind kind, const AnalysisCase& c, const AnalysisOptions& options,
                         const std::function<void(const v1::JobEvent&)>& on_event = {});
  /// Any analysis the server runs as a job, by name (e.g. "hopf"), watched to the end.
  AnalysisReport analyse(const std::string& analysis, const AnalysisCase& c, const AnalysisOptions& options);
  /// The same with the request as built by the caller (e.g. identify's measurements), its job's
  /// events passed to `on_event`.
  AnalysisReport analyse(const std::string& analysis, const v1::AnalysisRequest& request,
                         const std::function<void(const v1::JobEvent&)>& on_event = {});

  /// Cases evaluated for named outputs in one BatchEvaluate call (the server's cache and call
  /// budget): one result per case, in order; a case that failed is a result with its error.
  v1::BatchEvaluateResponse batchEvaluate(const std::vector<AnalysisCase>& cases, const std::vector<CaseOutput>& outputs);

  v1::Job startJob(const v1::JobRequest& request);
  /// The job with its result, however large: a result left out of GetJob (Job.result_bytes set)
  /// is streamed with GetJobResult and put in place.
  v1::Job getJob(const std::string& id);
  /// A job's result through GetJobResult, reassembled (proto/convert/result_assembly.hpp).
  v1::JobResult getJobResult(const std::string& id);
  /// Deletes a finished job (DeleteJob); the exit codes as every call's.
  v1::DeleteJobResponse deleteJob(const std::string& id);
  v1::Job cancelJob(const std::string& id);
  /// A new job with a finished job's stored request (RerunJob).
  v1::Job rerunJob(const std::string& id);
  /// One page of summaries of the jobs `filter`'s state, kind and owner match (its page fields are set here).
  v1::ListJobsResponse listJobs(const v1::ListJobsRequest& filter, int page_size, const std::string& page_token);
  /// The server's versions, libraries, work limits and outputs (GetModelInfo).
  v1::GetModelInfoResponse modelInfo();
  /// Streams the events after `after` to `on_event` until the job is final (reconnecting after a
  /// dropped stream), then returns the job. Throws RemoteError(3) when it failed or was cancelled
  /// and `fail_on_unsuccessful`.
  v1::Job watch(const std::string& id, const std::function<void(const v1::JobEvent&)>& on_event,
                bool fail_on_unsuccessful = true);

 private:
  v1::Job startJobNow(const v1::JobRequest& request);
  void prepare(grpc::ClientContext& ctx, double deadline_s) const;
  /// throwRemote with, for UNAVAILABLE, what to check about TLS.
  [[noreturn]] void fail(const grpc::Status& s, const std::string& what) const;
  /// A unary job-control call by job id (GetJob, CancelJob, DeleteJob) with its deadline and
  /// the exit-code mapping of a failure.
  template <typename Request, typename Reply>
  Reply jobCall(grpc::Status (v1::WheelsetService::Stub::*rpc)(grpc::ClientContext*, const Request&, Reply*),
                const char* name, const std::string& id);
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::WheelsetService::Stub> stub_;
  std::string token_;
  bool tls_ = false;
};

/// The exit code and message of a failed call (INVALID_ARGUMENT -> 2, UNAVAILABLE/DEADLINE -> 4,
/// RESOURCE_EXHAUSTED -> 4 "server busy" for a full queue, but 1 for a reply larger than the
/// client's message limit, which no retry fixes).
[[noreturn]] void throwRemote(const grpc::Status& s, const std::string& what);

/// A job's state and kind as users read them, never the enum names: "succeeded", "optimisation".
std::string stateName(v1::JobState s);
std::string kindName(v1::JobKind k);
/// A one-line description of a job event for the progress line.
std::string describeEvent(const v1::JobEvent& e);

}  // namespace wheelset::cli
