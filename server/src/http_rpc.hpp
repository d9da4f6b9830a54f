#pragma once
// The HTTP gateway's calls into the service (http_gateway.hpp): through the server's in-process
// channel, so that authentication, roles, validation, budgets and the RPC log lines are exactly
// those of a gRPC client's call.
//
// Any unary method of wheelset.v1.WheelsetService by its name (grpc::GenericStub and the
// generated descriptor pool); JSON <-> protobuf by protobuf's JSON mapping with the proto field
// names (snake_case), enums by name, int64 as JSON strings, every primitive field printed, and
// unknown input fields refused.

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include "http_status.hpp"
#include "wheelset/v1/wheelset.grpc.pb.h"

namespace wheelset::server {

/// The in-process channel's receive limit: the service's largest unary reply is below the 16 MiB
/// message limit (result_chunks.hpp) and a GetJobResult chunk below 2 MiB; twice the message
/// limit leaves room for framing.
inline constexpr int kGatewayReceiveBytes = 32 << 20;
/// A control call's deadline (GetJob, ListJobs, CancelJob, StartStudy, ...): they read or write
/// the store and return; 30 s is far beyond a loaded store's slowest answer.
inline constexpr std::chrono::seconds kControlCallDeadline{30};
/// Added to the call budget for a compute call's deadline (Evaluate, BatchEvaluate, the analyses):
/// the wait for a compute slot and the reply's serialisation come on top of the computation.
inline constexpr std::chrono::seconds kComputeDeadlineSlack{5};
/// An Authorization header longer than this is refused (a token file's first line is at most
/// 4096 bytes, clients/cli; "Bearer " and headroom added).
inline constexpr std::size_t kMaxAuthorizationChars = 4200;

/// The request's JSON into `message` (empty text: the default message); HttpError 400 naming
/// the parse error (and the unknown field) otherwise.
void parseJsonMessage(std::string_view json, google::protobuf::Message* message);
/// The message as the gateway's JSON (one line: an SSE data line holds it).
std::string messageJson(const google::protobuf::Message& message);

/// The service's method called `name` ("Evaluate"), nullptr for none.
const google::protobuf::MethodDescriptor* serviceMethod(std::string_view name);
/// Whether a method computes (Evaluate, BatchEvaluate, an analysis): it gets the compute deadline.
bool isComputeMethod(const google::protobuf::MethodDescriptor& method);

/// A call's context: the caller's `Authorization` header passed on as the metadata
/// `authorization` (HttpError 401 for a header gRPC cannot carry).
void prepareContext(grpc::ClientContext& ctx, const std::string& authorization);
/// The field a refused call names (its trailing metadata wheelset-invalid-field), or "".
std::string invalidFieldOf(const grpc::ClientContext& ctx);
/// The user the finished call ran as (its trailing metadata wheelset-caller), noted for the
/// request's log line (noteRequestUser); nothing when the call was not authenticated.
void noteCallerOf(const grpc::ClientContext& ctx);

class RpcClient {
 public:
  /// `call_budget`: the server's --max-call-seconds, the base of a compute call's deadline.
  RpcClient(std::shared_ptr<grpc::Channel> channel, std::chrono::duration<double> call_budget);

  /// A unary call of `method` with `request` into `response` (of the method's types); HttpError
  /// with the status's HTTP code, message and field when refused.
  void call(const google::protobuf::MethodDescriptor& method, const std::string& authorization,
            const google::protobuf::Message& request, google::protobuf::Message* response);
  /// The same by name, for a typed request and response.
  void call(std::string_view method, const std::string& authorization, const google::protobuf::Message& request,
            google::protobuf::Message* response);

  /// The typed stub on the same channel, for the streaming methods (WatchJob, GetJobResult).
  v1::WheelsetService::Stub& stub() { return *stub_; }
  std::chrono::system_clock::duration deadlineOf(const google::protobuf::MethodDescriptor& method) const;

 private:
  std::shared_ptr<grpc::Channel> channel_;
  grpc::GenericStub generic_;
  std::unique_ptr<v1::WheelsetService::Stub> stub_;
  std::chrono::system_clock::duration compute_deadline_;
};

}  // namespace wheelset::server
