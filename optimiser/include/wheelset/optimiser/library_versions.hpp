#pragma once
// The versions of the solvers behind the optimiser, for `--version` (wheelset/case/version.hpp):
// from their headers at build time, so that asking links neither (a program lists the ones it
// links: the job worker Ceres, the optimisation worker Ipopt, the `wheelset` program both).

#include "wheelset/case/version.hpp"

namespace wheelset::optimiser {

LibraryVersion ceresLibrary();
LibraryVersion ipoptLibrary();

}  // namespace wheelset::optimiser
