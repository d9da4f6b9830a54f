#include "server_libraries.hpp"

#include <sqlite3.h>

#include "library_versions.hpp"
#include "wheelset/optimiser/library_versions.hpp"

namespace wheelset::server {

std::vector<LibraryVersion> serverLibraries() {
  return {proto::protobufLibrary(), proto::grpcLibrary(), {"SQLite", sqlite3_libversion()}, optimiser::ceresLibrary()};
}

}  // namespace wheelset::server
