// Ipopt's version apart from Ceres's (library_versions_ceres.cpp): each program's --version names
// only what it links, and this object reaches only the programs that ask for Ipopt.
#include <IpoptConfig.h>

#include "wheelset/optimiser/library_versions.hpp"

namespace wheelset::optimiser {

LibraryVersion ipoptLibrary() { return {"Ipopt", IPOPT_VERSION}; }

}  // namespace wheelset::optimiser
