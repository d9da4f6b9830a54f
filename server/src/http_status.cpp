#include "http_status.hpp"

#include <nlohmann/json.hpp>

#include "service.hpp"

namespace wheelset::server {

int httpStatusOf(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK: return 200;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE: return 400;
    case grpc::StatusCode::UNAUTHENTICATED: return 401;
    case grpc::StatusCode::PERMISSION_DENIED: return 403;
    case grpc::StatusCode::NOT_FOUND: return 404;
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::ALREADY_EXISTS: return 409;
    case grpc::StatusCode::RESOURCE_EXHAUSTED: return 429;
    case grpc::StatusCode::CANCELLED: return 499;
    case grpc::StatusCode::UNIMPLEMENTED: return 501;
    case grpc::StatusCode::UNAVAILABLE: return 503;
    case grpc::StatusCode::DEADLINE_EXCEEDED: return 504;
    default: return 500;
  }
}

HttpError::HttpError(int status, std::string c, const std::string& message, std::string f)
    : std::runtime_error(message), http_status(status), code(std::move(c)), field(std::move(f)) {}

HttpError errorOfStatus(const grpc::Status& status, const std::string& field) {
  return HttpError(httpStatusOf(status.error_code()), statusCodeName(status.error_code()), status.error_message(), field);
}

std::string errorJson(const HttpError& e) {
  nlohmann::json error = {{"code", e.code}, {"http_status", e.http_status}, {"message", e.what()}};
  if (!e.field.empty()) error["field"] = e.field;
  return nlohmann::json{{"error", error}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace wheelset::server
