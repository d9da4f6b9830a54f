#include "library_versions.hpp"

#include <google/protobuf/stubs/common.h>
#include <grpcpp/version_info.h>

namespace wheelset::proto {

LibraryVersion protobufLibrary() {
  // GOOGLE_PROTOBUF_VERSION is major * 1e6 + minor * 1e3 + patch, e.g. 3021012.
  constexpr int v = GOOGLE_PROTOBUF_VERSION;
  return {"protobuf", std::to_string(v / 1000000) + "." + std::to_string(v / 1000 % 1000) + "." + std::to_string(v % 1000)};
}

LibraryVersion grpcLibrary() { return {"gRPC", GRPC_CPP_VERSION_STRING}; }

}  // namespace wheelset::proto
