#pragma once
// An error that becomes a gRPC status at the service boundary. Everything below the service
// class (translation, store, executor, jobs) throws it for a condition the caller must see with
// a specific code; the service maps it 1:1 (and a wheelset::ValidationError to INVALID_ARGUMENT).

#include <grpcpp/support/status.h>

#include <stdexcept>
#include <string>

namespace wheelset::server {

class RpcError : public std::runtime_error {
 public:
  RpcError(grpc::StatusCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  grpc::StatusCode code() const { return code_; }
  grpc::Status status() const { return grpc::Status(code_, what()); }

 private:
  grpc::StatusCode code_;
};

}  // namespace wheelset::server
