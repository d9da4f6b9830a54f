#pragma once
// The versions of the RPC libraries, for `--version` (wheelset/case/version.hpp): from their
// headers at build time, so that asking links nothing (a job worker has protobuf, not gRPC).

#include "wheelset/case/version.hpp"

namespace wheelset::proto {

LibraryVersion protobufLibrary();
LibraryVersion grpcLibrary();

}  // namespace wheelset::proto
