#include "remote_client.hpp"

#include <grpcpp/grpcpp.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "remote_tls.hpp"
#include "report_message.hpp"
#include "result_assembly.hpp"
#include "wheelset/case/work_estimate.hpp"
#include "wheelset/numerics/numerical_error.hpp"

namespace wheelset::cli {

namespace {

// Quick analyses take milliseconds to a second; the deadline only guards against a hung server.
constexpr double kQuickCallDeadline_s = 300.0;
// Job control calls are bookkeeping on the server.
constexpr double kControlCallDeadline_s = 30.0;
// A watch stream is re-opened this often (and after a dropped connection).
constexpr double kWatchStreamDeadline_s = 3600.0;
// A report may be up to the server's message limit (16 MiB; reports are bounded below it, and a
// job's result of any size comes in chunks below it).
constexpr int kMaxReceiveMessageBytes = 16 * 1024 * 1024;
// A job's result streamed (GetJobResult): bounded only by its size, at a pace of well over
// 10 MB/s even on a slow link, so 144 MB in well under this.
constexpr double kResultStreamDeadline_s = 600.0;
// A report estimated larger than this (work_estimate.hpp, within 2x) runs as a job, its result
// streamed in chunks (GetJobResult), instead of a unary reply that must fit the 16 MiB message
// limit: `spectra --df 0.005` is some 40 MB. 2x the bound stays well under the limit.
constexpr double kMaxUnaryReportBytes = 4 << 20;
// Reconnect attempts of a watcher whose stream dropped (the server restarting, say).
constexpr int kWatchReconnects = 20;
constexpr std::chrono::milliseconds kReconnectPause{500};

// An estimate that cannot be made (an option the server will refuse, say) leaves the call unary:
// the server names the error.
bool largeReport(AnalysisKind kind, const AnalysisCase& c, const AnalysisOptions& options) {
  try {
    return estimateAnalysis(kind, c, options).result_bytes > kMaxUnaryReportBytes;
  } catch (const std::exception&) {
    return false;
  }
}

const char* rpcName(AnalysisKind k) {
  switch (k) {
    case AnalysisKind::kModes: return "Modes";
    case AnalysisKind::kReceptance: return "Receptance";
    case AnalysisKind::kTrack: return "TrackReceptance";
    case AnalysisKind::kFrf: return "VerticalFrf";
    case AnalysisKind::kSpectra: return "VerticalSpectra";
    case AnalysisKind::kForces: return "ContactForces";
    case AnalysisKind::kCreep: return "CreepCurve";
    case AnalysisKind::kStationary: return "StationaryRegimes";
    case AnalysisKind::kStability: return "Stability";
    case AnalysisKind::kForced: return "LinearForcedResponse";
    case AnalysisKind::kFreeMotion: return "StartAnalysis";  // a job (isLongAnalysis)
    case AnalysisKind::kParameters: return "Parameters";
    case AnalysisKind::kMotor: return "MotorCharacteristic";
    case AnalysisKind::kCampbell: return "Campbell";
    case AnalysisKind::kStartUp: return "StartAnalysis";  // a job (isLongAnalysis)
    case AnalysisKind::kBifurcation: return "StartAnalysis";  // a job (isLongAnalysis)
  }
  return "?";
}

}  // namespace

namespace {
bool detach_jobs = false;
}  // namespace

void setDetachJobs(bool detach) { detach_jobs = detach; }
bool detachJobs() { return detach_jobs; }

std::set<std::string> remoteOptionNames() {
  std::set<std::string> names = {"server", "token-file"};
  for (const auto& o : tlsOptionNames()) names.insert(o);
  return names;
}

// A token is "wst_" + 64 hex digits; a first line longer than this is not one (and /dev/zero
// or a binary file must not be read forever).
constexpr std::size_t kMaxTokenLineBytes = 4096;

std::string readTokenFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f)
    throw RemoteError(kExitInvalidInput, "--token-file '" + path + "' cannot be read: " + std::strerror(errno));
  std::string line;
  for (int c; (c = std::fgetc(f)) != EOF && c != '\n' && line.size() <= kMaxTokenLineBytes;)
    line.push_back(static_cast<char>(c));
  std::fclose(f);
  if (line.size() > kMaxTokenLineBytes)
    throw RemoteError(kExitInvalidInput, "--token-file '" + path + "': its first line is longer than " +
                                             std::to_string(kMaxTokenLineBytes) + " bytes, so it is no token");
  // Metadata must be printable ASCII (gRPC aborts the process on anything else).
  for (const char c : line)
    if ((c < 0x20 || c > 0x7e) && c != '\t' && c != '\r')
      throw RemoteError(kExitInvalidInput, "--token-file '" + path +
                                               "': its first line holds a byte that is not printable ASCII; a token "
                                               "is 'wst_' and 64 hex digits");
  const auto first = line.find_first_not_of(" \t\r");
  const auto last = line.find_last_not_of(" \t\r");
  line = first == std::string::npos ? "" : line.substr(first, last - first + 1);
  if (line.empty())
    throw RemoteError(kExitInvalidInput, "--token-file '" + path + "' is empty: its first line is the token");
  return line;
}

void throwRemote(const grpc::Status& s, const std::string& what) {
  const std::string msg = what + ": " + s.error_message() + " (" + std::to_string(s.error_code()) + ")";
  switch (s.error_code()) {
    case grpc::StatusCode::FAILED_PRECONDITION:
      // The model could not solve the case: exit 1, as the same failure locally; otherwise a
      // job in the wrong state, which the user's request must change.
      if (s.error_message().rfind(kNumericalErrorPrefix, 0) == 0) throw RemoteError(1, s.error_message());
      throw RemoteError(kExitInvalidInput, s.error_message());
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE:  // a case outside the model's domain: invalid input, as locally
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:  // another token or role is needed: the user's to change
      throw RemoteError(kExitInvalidInput, s.error_message());
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      // Over the server's work budget: the request must change, like invalid input.
      if (s.error_message().rfind("Over budget.", 0) == 0) throw RemoteError(kExitInvalidInput, s.error_message());
      // gRPC's own refusal of a reply over the receive limit carries this code too: not the
      // server's state, and no retry helps (results come in chunks: GetJobResult).
      if (s.error_message().find("larger than max") != std::string::npos)
        throw RemoteError(1, what + ": the server's reply is larger than this client's message limit (" +
                                 std::to_string(kMaxReceiveMessageBytes >> 20) + " MiB): " + s.error_message());
      throw RemoteError(kExitServerUnavailable, "server busy: " + msg);
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      throw RemoteError(kExitServerUnavailable, "server unavailable: " + msg);
    default: throw RemoteError(1, msg);
  }
}

namespace {

std::shared_ptr<grpc::Channel> channel(const std::string& address, const ClientTls& tls) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(kMaxReceiveMessageBytes);
  const auto credentials = channelCredentials(tls, &args);
  return grpc::CreateCustomChannel(address, credentials, args);
}

}  // namespace

RemoteClient::RemoteClient(const std::string& address, const std::string& token, const ClientTls& tls)
    : channel_(channel(address, tls)),
      stub_(v1::WheelsetService::NewStub(channel_)),
      token_(token),
      tls_(tls.enabled) {}

void RemoteClient::fail(const grpc::Status& s, const std::string& what) const {
  // A refused handshake reaches the client as UNAVAILABLE: the message says what TLS needs.
  if (s.error_code() == grpc::StatusCode::UNAVAILABLE)
    throwRemote(grpc::Status(s.error_code(), s.error_message() + tlsHint(tls_, s.error_message())), what);
  throwRemote(s, what);
}

RemoteClient RemoteClient::fromArgs(const Args& a) {
  const char* env = std::getenv("WHEELSET_TOKEN_FILE");
  const std::string token_file = a.text("token-file", env ? env : "");
  return RemoteClient(a.text("server", ""), token_file.empty() ? "" : readTokenFile(token_file), clientTlsFromArgs(a));
}

void RemoteClient::prepare(grpc::ClientContext& ctx, double deadline_s) const {
  ctx.set_deadline(std::chrono::system_clock::now() +
                   std::chrono::milliseconds(static_cast<long long>(deadline_s * 1000)));
  if (!token_.empty()) ctx.AddMetadata("authorization", "Bearer " + token_);
}

AnalysisReport RemoteClient::analyse(AnalysisKind kind, const AnalysisCase& c, const AnalysisOptions& options,
                                     const std::function<void(const v1::JobEvent&)>& on_event) {
  const v1::AnalysisRequest request = proto::toRequest(c, options);
  if (isLongAnalysis(kind, options) || detach_jobs || largeReport(kind, c, options))
    return analyse(std::string(toString(kind)), request, on_event);
  grpc::ClientContext ctx;
  prepare(ctx, kQuickCallDeadline_s);
  v1::AnalysisReport reply;
  grpc::Status s;
  switch (kind) {
    case AnalysisKind::kModes: s = stub_->Modes(&ctx, request, &reply); break;
    case AnalysisKind::kReceptance: s = stub_->Receptance(&ctx, request, &reply); break;
    case AnalysisKind::kTrack: s = stub_->TrackReceptance(&ctx, request, &reply); break;
    case AnalysisKind::kFrf: s = stub_->VerticalFrf(&ctx, request, &reply); break;
    case AnalysisKind::kSpectra: s = stub_->VerticalSpectra(&ctx, request, &reply); break;
    case AnalysisKind::kForces: s = stub_->ContactForces(&ctx, request, &reply); break;
    case AnalysisKind::kCreep: s = stub_->CreepCurve(&ctx, request, &reply); break;
    case AnalysisKind::kStationary: s = stub_->StationaryRegimes(&ctx, request, &reply); break;
    case AnalysisKind::kStability: s = stub_->Stability(&ctx, request, &reply); break;
    case AnalysisKind::kForced: s = stub_->LinearForcedResponse(&ctx, request, &reply); break;
    case AnalysisKind::kParameters: s = stub_->Parameters(&ctx, request, &reply); break;
    case AnalysisKind::kMotor: s = stub_->MotorCharacteristic(&ctx, request, &reply); break;
    case AnalysisKind::kFreeMotion: throw RemoteError(1, "free-motion is a job");  // isLongAnalysis: not reached
    case AnalysisKind::kCampbell: s = stub_->Campbell(&ctx, request, &reply); break;
    case AnalysisKind::kStartUp: throw RemoteError(1, "start-up is a job");  // isLongAnalysis: not reached
    case AnalysisKind::kBifurcation: throw RemoteError(1, "bifurcation is a job");  // isLongAnalysis: not reached
  }
  if (!s.ok()) fail(s, rpcName(kind));
  return proto::fromMessage(reply);
}

AnalysisReport RemoteClient::analyse(const std::string& analysis, const AnalysisCase& c, const AnalysisOptions& options) {
  return analyse(analysis, proto::toRequest(c, options));
}

AnalysisReport RemoteClient::analyse(const std::string& analysis, const v1::AnalysisRequest& request,
                                     const std::function<void(const v1::JobEvent&)>& on_event) {
  v1::JobRequest r;
  r.mutable_analysis()->set_analysis(analysis);
  *r.mutable_analysis()->mutable_request() = request;
  const v1::Job started = startJob(r);
  std::fprintf(stderr, "%s: job %s on the server\n", analysis.c_str(), started.job_id().c_str());
  const v1::Job done = watch(started.job_id(), [&on_event](const v1::JobEvent& e) {
    if (on_event) on_event(e);
  });
  return proto::fromMessage(done.result().analysis());
}

v1::BatchEvaluateResponse RemoteClient::batchEvaluate(const std::vector<AnalysisCase>& cases,
                                                     const std::vector<CaseOutput>& outputs) {
  v1::BatchEvaluateRequest request;
  for (const AnalysisCase& c : cases) *request.add_cases() = proto::toMessage(c);
  for (CaseOutput o : outputs) request.add_outputs(info(o).name);
  grpc::ClientContext ctx;
  prepare(ctx, kQuickCallDeadline_s);
  v1::BatchEvaluateResponse reply;
  const grpc::Status s = stub_->BatchEvaluate(&ctx, request, &reply);
  if (!s.ok()) fail(s, "BatchEvaluate");
  if (reply.results_size() != static_cast<int>(cases.size()))
    throw RemoteError(1, "BatchEvaluate: " + std::to_string(reply.results_size()) + " results for " +
                             std::to_string(cases.size()) + " cases");
  return reply;
}

v1::Job RemoteClient::startJob(const v1::JobRequest& request) {
  const v1::Job j = startJobNow(request);
  if (detach_jobs) throw JobDetached{j};
  return j;
}

v1::Job RemoteClient::startJobNow(const v1::JobRequest& request) {
  grpc::ClientContext ctx;
  prepare(ctx, kControlCallDeadline_s);
  v1::StartJobResponse reply;
  grpc::Status s;
  switch (request.kind_case()) {
    case v1::JobRequest::kStudy: s = stub_->StartStudy(&ctx, request.study(), &reply); break;
    case v1::JobRequest::kOptimisation: s = stub_->StartOptimisation(&ctx, request.optimisation(), &reply); break;
    case v1::JobRequest::kForced: s = stub_->StartForced(&ctx, request.forced(), &reply); break;
    case v1::JobRequest::kAnalysis: s = stub_->StartAnalysis(&ctx, request.analysis(), &reply); break;
    default: throw RemoteError(kExitInvalidInput, "a job request names its kind");
  }
  if (!s.ok()) fail(s, "starting the job");
  return reply.job();
}

template <typename Request, typename Reply>
Reply RemoteClient::jobCall(grpc::Status (v1::WheelsetService::Stub::*rpc)(grpc::ClientContext*, const Request&, Reply*),
                            const char* name, const std::string& id) {
  grpc::ClientContext ctx;
  prepare(ctx, kControlCallDeadline_s);
  Request req;
  req.set_job_id(id);
  Reply reply;
  const grpc::Status s = (stub_.get()->*rpc)(&ctx, req, &reply);
  if (!s.ok()) fail(s, std::string(name) + " " + id);
  return reply;
}

v1::Job RemoteClient::getJob(const std::string& id) {
  v1::Job job = jobCall(&v1::WheelsetService::Stub::GetJob, "GetJob", id).job();
  if (job.result_bytes() > 0 && !job.has_result()) *job.mutable_result() = getJobResult(id);
  return job;
}

v1::JobResult RemoteClient::getJobResult(const std::string& id) {
  grpc::ClientContext ctx;
  prepare(ctx, kResultStreamDeadline_s);
  v1::GetJobResultRequest req;
  req.set_job_id(id);
  auto reader = stub_->GetJobResult(&ctx, req);
  proto::ResultAssembler assembler;
  v1::JobResultChunk chunk;
  try {
    while (reader->Read(&chunk)) assembler.add(chunk);
  } catch (const std::exception& e) {
    ctx.TryCancel();
    reader->Finish();
    throw RemoteError(1, "GetJobResult " + id + ": " + e.what());
  }
  const grpc::Status s = reader->Finish();
  if (!s.ok()) fail(s, "GetJobResult " + id);
  try {
    return assembler.result();
  } catch (const std::exception& e) {
    throw RemoteError(1, "GetJobResult " + id + ": " + e.what());
  }
}

v1::DeleteJobResponse RemoteClient::deleteJob(const std::string& id) {
  return jobCall(&v1::WheelsetService::Stub::DeleteJob, "DeleteJob", id);
}

v1::Job RemoteClient::cancelJob(const std::string& id) {
  return jobCall(&v1::WheelsetService::Stub::CancelJob, "CancelJob", id).job();
}

v1::Job RemoteClient::rerunJob(const std::string& id) {
  return jobCall(&v1::WheelsetService::Stub::RerunJob, "RerunJob", id).job();
}

v1::GetModelInfoResponse RemoteClient::modelInfo() {
  grpc::ClientContext ctx;
  prepare(ctx, kControlCallDeadline_s);
  v1::GetModelInfoResponse reply;
  const grpc::Status s = stub_->GetModelInfo(&ctx, v1::GetModelInfoRequest(), &reply);
  if (!s.ok()) fail(s, "GetModelInfo");
  return reply;
}

v1::ListJobsResponse RemoteClient::listJobs(const v1::ListJobsRequest& filter, int page_size, const std::string& page_token) {
  grpc::ClientContext ctx;
  prepare(ctx, kControlCallDeadline_s);
  v1::ListJobsRequest req = filter;
  req.set_with_payload(false);
  req.set_page_size(page_size);
  req.set_page_token(page_token);  // summaries (with_payload unset): a page stays small
  v1::ListJobsResponse reply;
  const grpc::Status s = stub_->ListJobs(&ctx, req, &reply);
  if (!s.ok()) fail(s, "ListJobs");
  return reply;
}

v1::Job RemoteClient::watch(const std::string& id, const std::function<void(const v1::JobEvent&)>& on_event,
                            bool fail_on_unsuccessful) {
  std::int64_t after = 0;
  for (int attempt = 0;; ++attempt) {
    grpc::ClientContext ctx;
    prepare(ctx, kWatchStreamDeadline_s);
    v1::WatchJobRequest req;
    req.set_job_id(id);
    req.set_after_sequence(after);
    auto reader = stub_->WatchJob(&ctx, req);
    v1::JobEvent e;
    while (reader->Read(&e)) {
      after = e.sequence();
      on_event(e);
    }
    const grpc::Status s = reader->Finish();
    if (s.ok()) break;
    const bool transient = s.error_code() == grpc::StatusCode::UNAVAILABLE ||
                           s.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED;
    if (!transient || attempt >= kWatchReconnects) fail(s, "WatchJob " + id);
    std::this_thread::sleep_for(kReconnectPause);  // resume after `after` on the next stream
  }
  v1::Job job = getJob(id);
  if (fail_on_unsuccessful && job.state() != v1::JOB_STATE_SUCCEEDED)
    throw RemoteError(kExitJobFailed, "job " + id + " " + stateName(job.state()) +
                                          (job.error_message().empty() ? "" : ": " + job.error_message()));
  return job;
}

namespace {
// An enum value's name without its prefix, lower case, words apart: JOB_STATE_SUCCEEDED -> "succeeded".
std::string enumWords(std::string name, const std::string& prefix) {
  if (name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
  for (char& ch : name) ch = ch == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return name;
}
}  // namespace

std::string stateName(v1::JobState s) { return enumWords(v1::JobState_Name(s), "JOB_STATE_"); }

std::string kindName(v1::JobKind k) { return enumWords(v1::JobKind_Name(k), "JOB_KIND_"); }

std::string describeEvent(const v1::JobEvent& e) {
  char text[300];
  if (!e.message().empty() && e.current_point().empty() && (e.iteration() > 0 || e.evaluations_done() > 0))
    // A least-squares fit (identify, calibrate): its label, iteration, cost and evaluations.
    std::snprintf(text, sizeof text, "%s: %s iteration %d, cost %.6g, %lld evaluations", stateName(e.state()).c_str(),
                  e.message().c_str(), e.iteration(), e.objective(), static_cast<long long>(e.evaluations_done()));
  else if (e.iteration() > 0 || e.start() > 0)
    std::snprintf(text, sizeof text, "%s: start %d iteration %d, objective %.6g, best %.6g, %lld evaluations",
                  stateName(e.state()).c_str(), e.start(), e.iteration(), e.objective(), e.best_objective(),
                  static_cast<long long>(e.evaluations_done()));
  else if (e.evaluations_total() > 0)
    std::snprintf(text, sizeof text, "%s: %lld / %lld evaluations", stateName(e.state()).c_str(),
                  static_cast<long long>(e.evaluations_done()), static_cast<long long>(e.evaluations_total()));
  else
    std::snprintf(text, sizeof text, "%s%s%s", stateName(e.state()).c_str(), e.message().empty() ? "" : ": ",
                  e.message().c_str());
  return text;
}

}  // namespace wheelset::cli
