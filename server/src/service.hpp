#pragma once
// The gRPC service: a thin translation between wheelset.v1 and the library (translate.hpp,
// evaluation.hpp) and the job manager. Synchronous API; WatchJob is a synchronous
// server-streaming handler (it holds one server thread per watcher while it streams).

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "authorisation.hpp"
#include "budget.hpp"
#include "compute_slots.hpp"
#include "job_manager.hpp"
#include "job_store.hpp"
#include "wheelset/case/analyses.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/v1/wheelset.grpc.pb.h"

namespace wheelset::server {

struct ServiceOptions {
  int quick_slots = 0;       // quick calls computing at once (compute_slots.hpp), 0 = the cores
  // WatchJob streams at once (each holds a server thread while it streams); RESOURCE_EXHAUSTED
  // beyond. 64 leaves gRPC's thread pool room for the quick calls on a small machine.
  int max_watchers = 64;
  ServerLimits limits = ServerLimits::defaults();  // quick calls over limits.call are refused
};

/// DEADLINE_EXCEEDED (RpcError) when the call's deadline has passed or the client has gone.
void checkCallDeadline(grpc::ServerContext* ctx, const char* when);

class WheelsetService final : public v1::WheelsetService::Service {
 public:
  /// Callers are authenticated against the users of `store` (authorisation.hpp), read through a
  /// connection of the service's own.
  WheelsetService(JobStore& store, JobManager& jobs, ServiceOptions options);

  /// No user in the store: every call is admin "" (authorisation.hpp).
  bool open() { return users_.empty(); }

  /// Shutting down: new jobs are refused and watchers are told to reconnect (UNAVAILABLE).
  void beginShutdown() { draining_ = true; }
  /// Waits until no call of this service is in flight, or until `deadline`; true when idle.
  /// (gRPC's Shutdown(deadline) also waits for idle client connections to close, which a client
  /// that makes no call never does: the server then waits for in-flight calls itself and
  /// shuts down with an immediate deadline.)
  bool waitIdle(std::chrono::steady_clock::time_point deadline) const;
  /// Stops every in-flight call inside its computation (after the shutdown grace): each call runs
  /// under a token that is a child of this one (numerics/cancellation.hpp), with the call's
  /// deadline and its client's presence as well, so a call past its deadline or whose client
  /// went away stops computing within milliseconds and frees its compute slot.
  void cancelInFlight() { shutdown_token_.cancel("the server is shutting down"); }

  grpc::Status Evaluate(grpc::ServerContext* ctx, const v1::EvaluateRequest* req, v1::EvaluateResponse* res) override;
  grpc::Status BatchEvaluate(grpc::ServerContext* ctx, const v1::BatchEvaluateRequest* req,
                             v1::BatchEvaluateResponse* res) override;
  grpc::Status GetModelInfo(grpc::ServerContext* ctx, const v1::GetModelInfoRequest* req,
                            v1::GetModelInfoResponse* res) override;
  grpc::Status StartStudy(grpc::ServerContext* ctx, const v1::StartStudyRequest* req, v1::StartJobResponse* res) override;
  grpc::Status StartOptimisation(grpc::ServerContext* ctx, const v1::StartOptimisationRequest* req,
                                 v1::StartJobResponse* res) override;
  grpc::Status StartForced(grpc::ServerContext* ctx, const v1::StartForcedRequest* req, v1::StartJobResponse* res) override;
  grpc::Status StartAnalysis(grpc::ServerContext* ctx, const v1::StartAnalysisRequest* req,
                             v1::StartJobResponse* res) override;
  // The quick analyses (analysis_service.cpp).
#define WHEELSET_ANALYSIS_RPC(Rpc) \
  grpc::Status Rpc(grpc::ServerContext* ctx, const v1::AnalysisRequest* req, v1::AnalysisReport* res) override;
  WHEELSET_ANALYSIS_RPC(Modes)
  WHEELSET_ANALYSIS_RPC(Receptance)
  WHEELSET_ANALYSIS_RPC(TrackReceptance)
  WHEELSET_ANALYSIS_RPC(VerticalFrf)
  WHEELSET_ANALYSIS_RPC(VerticalSpectra)
  WHEELSET_ANALYSIS_RPC(ContactForces)
  WHEELSET_ANALYSIS_RPC(CreepCurve)
  WHEELSET_ANALYSIS_RPC(StationaryRegimes)
  WHEELSET_ANALYSIS_RPC(Stability)
  WHEELSET_ANALYSIS_RPC(LinearForcedResponse)
  WHEELSET_ANALYSIS_RPC(Parameters)
  WHEELSET_ANALYSIS_RPC(MotorCharacteristic)
  WHEELSET_ANALYSIS_RPC(Campbell)
#undef WHEELSET_ANALYSIS_RPC
  grpc::Status GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req, v1::GetJobResponse* res) override;
  grpc::Status ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest* req, v1::ListJobsResponse* res) override;
  grpc::Status CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req, v1::CancelJobResponse* res) override;
  grpc::Status WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                        grpc::ServerWriter<v1::JobEvent>* writer) override;
  grpc::Status RerunJob(grpc::ServerContext* ctx, const v1::RerunJobRequest* req, v1::StartJobResponse* res) override;
  grpc::Status GetJobResult(grpc::ServerContext* ctx, const v1::GetJobResultRequest* req,
                            grpc::ServerWriter<v1::JobResultChunk>* writer) override;
  grpc::Status DeleteJob(grpc::ServerContext* ctx, const v1::DeleteJobRequest* req, v1::DeleteJobResponse* res) override;

  /// How long a watcher waits for new events before it checks the call and the server again.
  static constexpr std::chrono::milliseconds kWatchPoll{250};
  static constexpr int kDefaultPageSize = 50;
  static constexpr int kMaxPageSize = 500;

 private:
  template <typename F>
  grpc::Status handle(grpc::ServerContext* ctx, const char* rpc, nlohmann::json detail, F&& body);
  grpc::Status handleCall(grpc::ServerContext* ctx, const char* rpc, nlohmann::json detail,
                          const std::function<void(nlohmann::json&)>& body);
  grpc::Status analyse(grpc::ServerContext* ctx, const char* rpc, AnalysisKind kind, const v1::AnalysisRequest& req,
                       v1::AnalysisReport* res);
  grpc::Status startJob(grpc::ServerContext* ctx, const char* rpc, const v1::JobRequest& r, v1::StartJobResponse* res);
  /// A compute slot for this call, its wait recorded in the call's log line.
  ComputeSlots::Slot computeSlot(grpc::ServerContext* ctx, nlohmann::json& detail);

  JobStore& store_;
  JobManager& jobs_;
  ServiceOptions options_;
  UserTable users_;
  ComputeSlots slots_;
  std::atomic<bool> draining_{false};
  std::atomic<int> in_flight_{0};  // calls inside handle()
  CancellationToken shutdown_token_;  // parent of every call's token
  std::atomic<int> watchers_{0};      // WatchJob streams open
};

/// The name of a status code, as grpc::StatusCode spells it ("INVALID_ARGUMENT").
const char* statusCodeName(grpc::StatusCode c);

/// A status message is carried in a header: gRPC clients refuse headers over 8 KiB (the call
/// then fails RESOURCE_EXHAUSTED instead of with its error), so every message is cut to half that.
inline constexpr std::size_t kMaxStatusMessageChars = 4096;
/// Maps the library's exceptions to a status: ValidationError INVALID_ARGUMENT (outside the
/// model's domain: OUT_OF_RANGE), NumericalError (ConvergenceError too) FAILED_PRECONDITION,
/// BudgetError RESOURCE_EXHAUSTED, RpcError its code, anything else INTERNAL; the message cut to
/// kMaxStatusMessageChars. Call inside a catch block.
grpc::Status statusOfCurrentException();

}  // namespace wheelset::server
