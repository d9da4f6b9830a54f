#pragma once
// The libraries wheelset-server links, for its --version and GetModelInfo (the same list, so that
// a client sees what the binary says): the solver's (Eigen, nlohmann-json), protobuf, gRPC,
// SQLite and Ceres (identification runs in the job worker, but the server links the request
// translation; never Ipopt, which only wheelset-optimise-worker links).

#include <vector>

#include "wheelset/case/version.hpp"

namespace wheelset::server {

/// The server's own libraries beyond the solver's (versionText() adds those).
std::vector<LibraryVersion> serverLibraries();

}  // namespace wheelset::server
