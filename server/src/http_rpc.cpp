#include "http_rpc.hpp"

#include <google/protobuf/util/json_util.h>

#include <optional>

#include "http_request.hpp"
#include "invalid_field.hpp"

namespace wheelset::server {

namespace {

constexpr const char* kServiceName = "wheelset.v1.WheelsetService";
constexpr std::string_view kUnknownFieldMarker = "Cannot find field";

// protobuf's message for an unknown field names it, after the path of the message holding it
// in parentheses: "(optimisation) foo: Cannot find field." -> "optimisation.foo".
std::string unknownFieldOf(const std::string& message) {
  const auto marker = message.find(kUnknownFieldMarker);
  if (marker == std::string::npos) return "";
  std::string head = message.substr(0, marker);
  while (!head.empty() && (head.back() == ' ' || head.back() == ':')) head.pop_back();
  const auto start = head.find_last_of(" )");
  const std::string field = start == std::string::npos ? head : head.substr(start + 1);
  const auto close = head.rfind(')'), open = head.rfind('(');
  if (close == std::string::npos || open == std::string::npos || open > close || close + 1 < head.size() - field.size() - 1)
    return field;
  const std::string path = head.substr(open + 1, close - open - 1);
  return path.empty() ? field : path + "." + field;
}

bool printableAscii(const std::string& text) {
  for (const char c : text)
    if (c < 0x20 || c > 0x7E) return false;
  return true;
}

}  // namespace

void parseJsonMessage(std::string_view json, google::protobuf::Message* message) {
  if (json.find_first_not_of(" \t\r\n") == std::string_view::npos) return;  // no body: the default message
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(google::protobuf::StringPiece(json.data(), json.size()),
                                                                  message, options);
  if (!status.ok()) {
    const std::string text(status.message());
    throw HttpError(400, "INVALID_ARGUMENT",
                    "the request body is not a valid " + message->GetDescriptor()->full_name() + " JSON: " + text,
                    unknownFieldOf(text));
  }
}

std::string messageJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok()) throw HttpError(500, "INTERNAL", "the reply does not print as JSON: " + std::string(status.message()));
  return out;
}

const google::protobuf::MethodDescriptor* serviceMethod(std::string_view name) {
  const auto* service = google::protobuf::DescriptorPool::generated_pool()->FindServiceByName(kServiceName);
  return service ? service->FindMethodByName(std::string(name)) : nullptr;
}

bool isComputeMethod(const google::protobuf::MethodDescriptor& method) {
  return method.name() == "Evaluate" || method.name() == "BatchEvaluate" ||
         method.input_type() == v1::AnalysisRequest::descriptor();
}

void prepareContext(grpc::ClientContext& ctx, const std::string& authorization) {
  if (!authorization.empty()) {
    if (authorization.size() > kMaxAuthorizationChars || !printableAscii(authorization))
      throw HttpError(401, "UNAUTHENTICATED",
                      "the Authorization header is not 'Bearer <token>' in printable ASCII of at most " +
                          std::to_string(kMaxAuthorizationChars) + " characters");
    ctx.AddMetadata("authorization", authorization);
  }
}

namespace {
std::optional<std::string> trailer(const grpc::ClientContext& ctx, const char* key) {
  const auto& trailers = ctx.GetServerTrailingMetadata();
  const auto it = trailers.find(key);
  if (it == trailers.end()) return std::nullopt;
  return decodeMetadataText(std::string_view(it->second.data(), it->second.size()));
}
}  // namespace

std::string invalidFieldOf(const grpc::ClientContext& ctx) { return trailer(ctx, kInvalidFieldMetadata).value_or(""); }

void noteCallerOf(const grpc::ClientContext& ctx) {
  if (auto name = trailer(ctx, kCallerMetadata)) noteRequestUser(*name);
}

RpcClient::RpcClient(std::shared_ptr<grpc::Channel> channel, std::chrono::duration<double> call_budget)
    : channel_(std::move(channel)), generic_(channel_), stub_(v1::WheelsetService::NewStub(channel_)),
      compute_deadline_(std::chrono::duration_cast<std::chrono::system_clock::duration>(call_budget) +
                        kComputeDeadlineSlack) {}

std::chrono::system_clock::duration RpcClient::deadlineOf(const google::protobuf::MethodDescriptor& method) const {
  return isComputeMethod(method) ? compute_deadline_ : std::chrono::system_clock::duration(kControlCallDeadline);
}

void RpcClient::call(const google::protobuf::MethodDescriptor& method, const std::string& authorization,
                     const google::protobuf::Message& request, google::protobuf::Message* response) {
  grpc::ClientContext ctx;
  prepareContext(ctx, authorization);
  ctx.set_deadline(std::chrono::system_clock::now() + deadlineOf(method));
  const std::string bytes = request.SerializeAsString();
  grpc::Slice slice(bytes);
  const grpc::ByteBuffer sent(&slice, 1);
  grpc::CompletionQueue cq;
  const auto rpc = generic_.PrepareUnaryCall(&ctx, "/" + method.service()->full_name() + "/" + method.name(), sent, &cq);
  rpc->StartCall();
  grpc::ByteBuffer received;
  grpc::Status status;
  int tag = 0;
  rpc->Finish(&received, &status, &tag);
  void* got = nullptr;
  bool ok = false;
  cq.Next(&got, &ok);
  cq.Shutdown();
  while (cq.Next(&got, &ok)) {}
  noteCallerOf(ctx);
  if (!status.ok()) throw errorOfStatus(status, invalidFieldOf(ctx));
  grpc::Slice whole;  // stays empty for an empty reply (every field at its default)
  if ((received.Valid() && !received.DumpToSingleSlice(&whole).ok()) ||
      !response->ParseFromArray(whole.begin(), static_cast<int>(whole.size())))
    throw HttpError(500, "INTERNAL", "the reply of " + method.name() + " does not parse");
}

void RpcClient::call(std::string_view method, const std::string& authorization, const google::protobuf::Message& request,
                     google::protobuf::Message* response) {
  const auto* m = serviceMethod(method);
  if (!m) throw HttpError(500, "INTERNAL", "the service has no method " + std::string(method));
  call(*m, authorization, request, response);
}

}  // namespace wheelset::server
