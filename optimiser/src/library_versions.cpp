#include "wheelset/optimiser/library_versions.hpp"

#include <IpoptConfig.h>
#include <ceres/version.h>

namespace wheelset::optimiser {

LibraryVersion ceresLibrary() { return {"Ceres", CERES_VERSION_STRING}; }

LibraryVersion ipoptLibrary() { return {"Ipopt", IPOPT_VERSION}; }

}  // namespace wheelset::optimiser
