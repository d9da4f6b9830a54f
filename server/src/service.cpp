#include "service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string_view>
#include <thread>

#include "evaluation.hpp"
#include "invalid_field.hpp"
#include "log.hpp"
#include "result_chunks.hpp"
#include "result_reader.hpp"
#include "rpc_error.hpp"
#include "server_libraries.hpp"
#include "translate.hpp"
#include "wheelset/case/version.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

const char* statusCodeName(grpc::StatusCode c) {
  switch (c) {
    case grpc::StatusCode::OK: return "OK";
    case grpc::StatusCode::CANCELLED: return "CANCELLED";
    case grpc::StatusCode::UNKNOWN: return "UNKNOWN";
    case grpc::StatusCode::INVALID_ARGUMENT: return "INVALID_ARGUMENT";
    case grpc::StatusCode::DEADLINE_EXCEEDED: return "DEADLINE_EXCEEDED";
    case grpc::StatusCode::NOT_FOUND: return "NOT_FOUND";
    case grpc::StatusCode::ALREADY_EXISTS: return "ALREADY_EXISTS";
    case grpc::StatusCode::PERMISSION_DENIED: return "PERMISSION_DENIED";
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return "RESOURCE_EXHAUSTED";
    case grpc::StatusCode::FAILED_PRECONDITION: return "FAILED_PRECONDITION";
    case grpc::StatusCode::ABORTED: return "ABORTED";
    case grpc::StatusCode::OUT_OF_RANGE: return "OUT_OF_RANGE";
    case grpc::StatusCode::UNIMPLEMENTED: return "UNIMPLEMENTED";
    case grpc::StatusCode::INTERNAL: return "INTERNAL";
    case grpc::StatusCode::UNAVAILABLE: return "UNAVAILABLE";
    case grpc::StatusCode::DATA_LOSS: return "DATA_LOSS";
    case grpc::StatusCode::UNAUTHENTICATED: return "UNAUTHENTICATED";
    default: return "?";
  }
}

namespace {

// DEADLINE_EXCEEDED when the call's deadline has passed or the client has gone.
void checkDeadline(grpc::ServerContext* ctx, const char* when) {
  if (ctx->IsCancelled() || std::chrono::system_clock::now() >= ctx->deadline())
    throw RpcError(grpc::StatusCode::DEADLINE_EXCEEDED, std::string("the call's deadline passed ") + when);
}

// The call's own cancellation: its deadline (system clock in gRPC, steady here), its client's
// presence, and the server's shutdown as the parent.
CancellationToken callToken(grpc::ServerContext* ctx, const CancellationToken& shutdown) {
  CancellationToken t = CancellationToken::childOf(shutdown);
  const auto deadline = ctx->deadline();
  if (deadline != std::chrono::system_clock::time_point::max()) {
    const auto left = deadline - std::chrono::system_clock::now();
    t.setDeadline(std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(left),
                  "the call's deadline passed");
  }
  t.setProbe([ctx] { return ctx->IsCancelled(); }, "the client went away");
  return t;
}

}  // namespace

namespace {
grpc::Status statusOf(grpc::StatusCode code, std::string_view message) {
  return grpc::Status(code, cutForMessage(message, kMaxStatusMessageChars));
}
}  // namespace

grpc::Status statusOfCurrentException() {
  try {
    throw;
  } catch (const RpcError& e) {
    if (e.status().error_message().size() <= kMaxStatusMessageChars) return e.status();
    return statusOf(e.status().error_code(), e.status().error_message());
  } catch (const BudgetError& e) {
    return statusOf(grpc::StatusCode::RESOURCE_EXHAUSTED, e.what());
  } catch (const ValidationError& e) {
    // Outside the model's domain: no stated rule broken, but no solution there (proto: OUT_OF_RANGE).
    return statusOf(e.outsideDomain() ? grpc::StatusCode::OUT_OF_RANGE : grpc::StatusCode::INVALID_ARGUMENT, e.what());
  } catch (const NumericalError& e) {
    // ConvergenceError included; the message starts with kNumericalErrorPrefix.
    return statusOf(grpc::StatusCode::FAILED_PRECONDITION, e.what());
  } catch (const std::exception& e) {
    return statusOf(grpc::StatusCode::INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return statusOf(grpc::StatusCode::INTERNAL, "internal error: unknown exception");
  }
}

namespace {
constexpr int kBatchThreads = 1;
int resolveSlots(int n) { return n > 0 ? n : std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }
}  // namespace

WheelsetService::WheelsetService(JobStore& store, JobManager& jobs, ServiceOptions options)
    : store_(store), jobs_(jobs), options_(std::move(options)), users_(store.path()),
      slots_(resolveSlots(options_.quick_slots)) {}

bool WheelsetService::waitIdle(std::chrono::steady_clock::time_point deadline) const {
  constexpr auto kIdlePoll = std::chrono::milliseconds(10);
  while (in_flight_.load() > 0) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(kIdlePoll);
  }
  return true;
}

ComputeSlots::Slot WheelsetService::computeSlot(grpc::ServerContext* ctx, nlohmann::json& detail) {
  double waited_ms = 0;
  ComputeSlots::Slot slot = slots_.acquire(ctx, &waited_ms);
  detail["slot_wait_ms"] = std::round(waited_ms * 1000) / 1000;
  return slot;
}

template <typename F>
grpc::Status WheelsetService::handle(grpc::ServerContext* ctx, const char* rpc, nlohmann::json detail, F&& body) {
  const auto t0 = std::chrono::steady_clock::now();
  ++in_flight_;
  struct Leave {
    std::atomic<int>& n;
    ~Leave() { --n; }
  } leave{in_flight_};
  grpc::Status status;
  const CancellationToken cancellation = callToken(ctx, shutdown_token_);
  const CancellationScope scope(&cancellation);
  std::optional<Caller> caller;
  try {
    caller = authenticate(users_, credentialsOf(*ctx));
    ctx->AddTrailingMetadata(kCallerMetadata, encodeMetadataText(caller->name));
    authorise(*caller, rpc);
    const CallerScope as(&*caller);
    body(detail);
  } catch (const CancelledError& e) {
    // Stopped inside the computation: by the deadline, the client's leaving or the shutdown.
    // gRPC marks a call cancelled when its deadline passes, so the probe may see it first.
    const bool late = e.cause() == CancelCause::kDeadline || std::chrono::system_clock::now() >= ctx->deadline();
    status = grpc::Status(draining_ ? grpc::StatusCode::UNAVAILABLE
                          : late    ? grpc::StatusCode::DEADLINE_EXCEEDED
                                    : grpc::StatusCode::CANCELLED,
                          e.what());
  } catch (...) {
    status = statusOfCurrentException();
    // The field to change, for a client that shows the error next to it (the HTTP gateway).
    if (const std::string field = invalidFieldOfCurrentException(); !field.empty())
      ctx->AddTrailingMetadata(kInvalidFieldMetadata, encodeMetadataText(field));
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json line = {{"event", "rpc"}, {"rpc", rpc}, {"peer", ctx->peer()}, {"code", statusCodeName(status.error_code())},
                         {"duration_ms", std::round(ms * 1000) / 1000}};
  if (!status.ok()) line["message"] = status.error_message();
  if (caller) line["user"] = caller->name;
  if (detail.is_object())
    for (auto& [k, v] : detail.items()) line[k] = v;
  logLine(std::move(line));
  return status;
}

grpc::Status WheelsetService::Evaluate(grpc::ServerContext* ctx, const v1::EvaluateRequest* req, v1::EvaluateResponse* res) {
  return handle(ctx, "Evaluate", {}, [&](nlohmann::json& detail) {
    const EvaluationSpec s = toEvaluation(*req);
    checkDeadline(ctx, "before the evaluation");
    std::optional<Evaluated> hit = cachedOne(store_, s.analysis_case, s.outputs);
    if (!hit) {  // computed: within its budget and a compute slot
      checkBudget(estimateEvaluation(s.analysis_case, s.outputs), options_.limits.call, "this evaluation");
      const ComputeSlots::Slot slot = computeSlot(ctx, detail);
      hit = evaluateOne(store_, s.analysis_case, s.outputs);
    }
    const Evaluated& e = *hit;
    checkDeadline(ctx, "during the evaluation");
    for (const auto& [k, v] : e.values) (*res->mutable_values())[k] = v;
    res->set_static_friction(e.static_friction);
    res->set_speed_m_s(e.speed_m_s);
    res->set_case_json(e.case_json);
    res->set_model_version(modelVersion());
    res->set_cached(e.cached);
    detail["cached"] = e.cached;
  });
}

grpc::Status WheelsetService::BatchEvaluate(grpc::ServerContext* ctx, const v1::BatchEvaluateRequest* req,
                                            v1::BatchEvaluateResponse* res) {
  return handle(ctx, "BatchEvaluate", {{"cases", req->cases_size()}}, [&](nlohmann::json& detail) {
    const BatchSpec b = toBatch(*req);
    WorkEstimate budget;
    for (std::size_t i = 0; i < b.cases.size(); ++i)
      budget = then(budget, estimateEvaluation(b.cases[i], b.outputs, indexedField("cases", i)));
    checkBudget(budget, options_.limits.call, "this batch");
    checkDeadline(ctx, "before the evaluation");
    // A compute slot is a core: the batch runs on its slot's one thread. On more threads it took
    // every core for the length of its deadline and the other calls' p99 doubled
    // (scripts/hostile_check.py); a batch that wants the cores is a study job.
    const ComputeSlots::Slot slot = computeSlot(ctx, detail);
    const auto results = evaluateMany(store_, b.cases, b.outputs, kBatchThreads);
    checkDeadline(ctx, "during the evaluation");
    int failed = 0, cached = 0;
    for (const auto& e : results) {
      auto* r = res->add_results();
      r->set_ok(e.ok);
      r->set_error(e.error);
      for (const auto& [k, v] : e.values) (*r->mutable_values())[k] = v;
      r->set_case_json(e.case_json);
      r->set_cached(e.cached);
      failed += e.ok ? 0 : 1;
      cached += e.cached ? 1 : 0;
    }
    res->set_failed(failed);
    res->set_model_version(modelVersion());
    detail["failed"] = failed;
    detail["cached"] = cached;
  });
}

grpc::Status WheelsetService::GetModelInfo(grpc::ServerContext* ctx, const v1::GetModelInfoRequest*,
                                           v1::GetModelInfoResponse* res) {
  return handle(ctx, "GetModelInfo", {}, [&](nlohmann::json&) {
    res->set_caller_name(currentCaller().name);
    res->set_caller_role(roleName(currentCaller().role));
    res->set_model_version(modelVersion());
    for (const auto& o : caseOutputs()) {
      auto* i = res->add_outputs();
      i->set_name(o.name);
      i->set_unit(o.unit);
      i->set_meaning(o.meaning);
      i->set_cost(info(o.cost).name);
    }
    for (const auto& f : AnalysisCase::numericFields()) res->add_numeric_case_fields(f);
    res->set_default_case_json(AnalysisCase{}.toJson().dump());
    res->set_server_version(WHEELSET_SERVER_VERSION);
    res->set_git_revision(gitRevision());
    res->set_project_version(projectVersion());
    // What `wheelset-server --version` lists: the solver's libraries and the server's own.
    for (const auto& l : solverLibraries()) (*res->mutable_library_versions())[l.name] = l.version;
    for (const auto& l : serverLibraries()) (*res->mutable_library_versions())[l.name] = l.version;
    auto* l = res->mutable_limits();
    l->set_max_call_cpu_seconds(options_.limits.call.max_cpu_seconds);
    l->set_max_job_cpu_seconds(options_.limits.job.max_cpu_seconds);
    l->set_max_request_memory_bytes(options_.limits.job.max_memory_bytes);
    l->set_max_call_result_bytes(options_.limits.call.max_result_bytes);
    l->set_max_job_result_bytes(options_.limits.job.max_result_bytes);
  });
}

grpc::Status WheelsetService::startJob(grpc::ServerContext* ctx, const char* rpc, const v1::JobRequest& r,
                                       v1::StartJobResponse* res) {
  return handle(ctx, rpc, {}, [&](nlohmann::json& detail) {
    if (draining_) throw RpcError(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
    *res->mutable_job() = jobs_.start(r, currentCaller().name);
    detail["job_id"] = res->job().job_id();
  });
}

grpc::Status WheelsetService::StartStudy(grpc::ServerContext* ctx, const v1::StartStudyRequest* req, v1::StartJobResponse* res) {
  v1::JobRequest r;
  *r.mutable_study() = *req;
  return startJob(ctx, "StartStudy", r, res);
}

grpc::Status WheelsetService::StartOptimisation(grpc::ServerContext* ctx, const v1::StartOptimisationRequest* req,
                                                v1::StartJobResponse* res) {
  v1::JobRequest r;
  *r.mutable_optimisation() = *req;
  return startJob(ctx, "StartOptimisation", r, res);
}

grpc::Status WheelsetService::StartForced(grpc::ServerContext* ctx, const v1::StartForcedRequest* req, v1::StartJobResponse* res) {
  v1::JobRequest r;
  *r.mutable_forced() = *req;
  return startJob(ctx, "StartForced", r, res);
}

grpc::Status WheelsetService::GetJob(grpc::ServerContext* ctx, const v1::GetJobRequest* req, v1::GetJobResponse* res) {
  return handle(ctx, "GetJob", {{"job_id", req->job_id()}}, [&](nlohmann::json&) { *res->mutable_job() = jobs_.get(req->job_id()); });
}

grpc::Status WheelsetService::ListJobs(grpc::ServerContext* ctx, const v1::ListJobsRequest* req, v1::ListJobsResponse* res) {
  return handle(ctx, "ListJobs", {}, [&](nlohmann::json& detail) {
    const int size = req->page_size() == 0 ? kDefaultPageSize : req->page_size();
    require(size >= 1 && size <= kMaxPageSize, "page_size", req->page_size(),
            "0 (default " + std::to_string(kDefaultPageSize) + ") or 1 <= page_size <= " + std::to_string(kMaxPageSize));
    require(v1::JobState_IsValid(req->state()), "state", req->state(), "state is a known JobState");
    require(v1::JobKind_IsValid(req->kind()), "kind", req->kind(), "kind is a known JobKind");
    if (req->owner().size() > kMaxUserNameChars) {
      std::string shown = "'";  // pieces appended one by one: GCC 12's -Wrestrict misfires on "x" + string
      shown.append(req->owner(), 0, kMaxUserNameChars).append("…' (").append(std::to_string(req->owner().size()));
      shown.append(" characters)");
      std::string rule = "owner is a user's name: at most ";
      rule.append(std::to_string(kMaxUserNameChars)).append(" characters");
      throw ValidationError("owner", shown, rule);
    }
    auto page = store_.list(JobStore::ListFilter{req->state(), req->kind(), req->owner()}, size, req->page_token(),
                            req->with_payload());
    for (auto& j : page.jobs) *res->add_jobs() = std::move(j);
    res->set_next_page_token(page.next_page_token);
    detail["jobs"] = res->jobs_size();
    if (req->kind() != v1::JOB_KIND_UNSPECIFIED) detail["kind"] = v1::JobKind_Name(req->kind());
    if (!req->owner().empty()) detail["owner_filter"] = req->owner();
  });
}

grpc::Status WheelsetService::CancelJob(grpc::ServerContext* ctx, const v1::CancelJobRequest* req, v1::CancelJobResponse* res) {
  return handle(ctx, "CancelJob", {{"job_id", req->job_id()}}, [&](nlohmann::json& detail) {
    authoriseCancel(currentCaller(), req->job_id(), jobs_.get(req->job_id(), false).owner());  // NOT_FOUND first
    *res->mutable_job() = jobs_.cancel(req->job_id());
    detail["state"] = v1::JobState_Name(res->job().state());
  });
}

grpc::Status WheelsetService::RerunJob(grpc::ServerContext* ctx, const v1::RerunJobRequest* req, v1::StartJobResponse* res) {
  return handle(ctx, "RerunJob", {{"rerun_of", req->job_id()}}, [&](nlohmann::json& detail) {
    if (draining_) throw RpcError(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
    *res->mutable_job() = jobs_.rerun(req->job_id(), currentCaller().name);
    detail["job_id"] = res->job().job_id();
  });
}

grpc::Status WheelsetService::WatchJob(grpc::ServerContext* ctx, const v1::WatchJobRequest* req,
                                       grpc::ServerWriter<v1::JobEvent>* writer) {
  return handle(ctx, "WatchJob", {{"job_id", req->job_id()}, {"after_sequence", req->after_sequence()}},
                [&](nlohmann::json& detail) {
    require(req->after_sequence() >= 0, "after_sequence", static_cast<double>(req->after_sequence()), "after_sequence >= 0");
    std::int64_t after = req->after_sequence();
    (void)jobs_.get(req->job_id(), false);  // NOT_FOUND before streaming anything
    // Each watcher holds a server thread while it streams: bounded, the rest are refused.
    if (++watchers_ > options_.max_watchers) {
      --watchers_;
      throw RpcError(grpc::StatusCode::RESOURCE_EXHAUSTED,
                     "too many jobs watched at once (" + std::to_string(options_.max_watchers) +
                         " streams, --max-watchers); retry later or poll GetJob");
    }
    struct Leave {
      std::atomic<int>& n;
      ~Leave() { --n; }
    } leave{watchers_};
    std::uint64_t seen = JobManager::kNoGeneration;
    int sent = 0;
    for (;;) {
      if (ctx->IsCancelled()) throw RpcError(grpc::StatusCode::CANCELLED, "the watcher went away");
      // Looked up again at every poll: a watcher whose user is revoked stops within kWatchPoll.
      (void)authenticate(users_, credentialsOf(*ctx));
      if (draining_ || jobs_.stopping())
        throw RpcError(grpc::StatusCode::UNAVAILABLE,
                       "the server is shutting down; reconnect and resume after sequence " + std::to_string(after));
      bool finished = false;
      const auto events = jobs_.waitEvents(req->job_id(), after, kWatchPoll, &finished, &seen);
      for (const auto& e : events) {
        if (!writer->Write(e)) throw RpcError(grpc::StatusCode::CANCELLED, "the watcher went away");
        after = e.sequence();
        ++sent;
      }
      detail["events_sent"] = sent;
      if (finished) return;
    }
  });
}

}  // namespace wheelset::server

namespace wheelset::server {

// For the RPCs defined in other files (analysis_service.cpp): the same authentication and authorisation, status
// mapping and log line as every RPC here.
grpc::Status WheelsetService::handleCall(grpc::ServerContext* ctx, const char* rpc, nlohmann::json detail,
                                         const std::function<void(nlohmann::json&)>& body) {
  return handle(ctx, rpc, std::move(detail), body);
}

void checkCallDeadline(grpc::ServerContext* ctx, const char* when) { checkDeadline(ctx, when); }

}  // namespace wheelset::server

namespace wheelset::server {

// A result of any size, in chunks below the message limit (result_chunks.hpp), read from the
// store piece by piece (result_reader.hpp) as the client takes them.
grpc::Status WheelsetService::GetJobResult(grpc::ServerContext* ctx, const v1::GetJobResultRequest* req,
                                           grpc::ServerWriter<v1::JobResultChunk>* writer) {
  return handle(ctx, "GetJobResult", {{"job_id", req->job_id()}}, [&](nlohmann::json& detail) {
    const int chunk = chunkBytes(req->max_chunk_bytes());
    const std::unique_ptr<ResultReader> reader = store_.openResult(req->job_id());
    detail["result_bytes"] = reader->size();
    int sent = 0;
    const bool whole = streamChunks(
        reader->size(), chunk, [&](std::int64_t offset, int n) { return reader->read(offset, n); },
        [&](const v1::JobResultChunk& c) {
          if (ctx->IsCancelled() || !writer->Write(c)) return false;
          ++sent;
          return true;
        });
    detail["chunks"] = sent;
    if (!whole) throw RpcError(grpc::StatusCode::CANCELLED, "the client went away after " + std::to_string(sent) + " chunks");
  });
}

grpc::Status WheelsetService::DeleteJob(grpc::ServerContext* ctx, const v1::DeleteJobRequest* req, v1::DeleteJobResponse* res) {
  return handle(ctx, "DeleteJob", {{"job_id", req->job_id()}}, [&](nlohmann::json& detail) {
    const JobStore::Deleted d = jobs_.remove(req->job_id());
    *res->mutable_job() = d.job;
    res->set_events_deleted(d.events);
    detail["state"] = v1::JobState_Name(d.job.state());
  });
}

}  // namespace wheelset::server
