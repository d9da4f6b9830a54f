#pragma once
// The HTTP side of an error (http_gateway.hpp): a gRPC status as an HTTP status, and every
// non-2xx API answer as one JSON shape,
//   {"error":{"code":"INVALID_ARGUMENT","http_status":400,"message":"...","field":"..."}}
// ("field" only when known: the trailing metadata wheelset-invalid-field, invalid_field.hpp).

#include <grpcpp/support/status.h>

#include <stdexcept>
#include <string>

namespace wheelset::server {

/// HTTP's status for a gRPC code: OK 200, INVALID_ARGUMENT and OUT_OF_RANGE 400, UNAUTHENTICATED
/// 401, PERMISSION_DENIED 403, NOT_FOUND 404, FAILED_PRECONDITION and ALREADY_EXISTS 409,
/// RESOURCE_EXHAUSTED 429, CANCELLED 499 (nginx's "client closed request"), UNIMPLEMENTED 501,
/// UNAVAILABLE 503, DEADLINE_EXCEEDED 504, any other 500.
int httpStatusOf(grpc::StatusCode code);

/// An API error: thrown by a route, answered by the gateway as errorJson.
struct HttpError : std::runtime_error {
  HttpError(int http_status, std::string code, const std::string& message, std::string field = "");
  int http_status;
  std::string code;   // a gRPC code name ("NOT_FOUND"), or the HTTP gateway's own ("UNSUPPORTED_MEDIA_TYPE")
  std::string field;  // the request field to change, or ""
};

/// The error of a refused call: its code's HTTP status, its message and the field it names.
HttpError errorOfStatus(const grpc::Status& status, const std::string& field = "");

/// {"error":{"code","http_status","message"[,"field"]}} (invalid UTF-8 replaced).
std::string errorJson(const HttpError& e);

}  // namespace wheelset::server
