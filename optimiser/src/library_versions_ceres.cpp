// Ceres's version apart from Ipopt's (library_versions_ipopt.cpp): each program's --version names
// only what it links, and this object reaches only the programs that ask for Ceres.
#include <ceres/version.h>

#include "wheelset/optimiser/library_versions.hpp"

namespace wheelset::optimiser {

LibraryVersion ceresLibrary() { return {"Ceres", CERES_VERSION_STRING}; }

}  // namespace wheelset::optimiser
