#pragma once
// The versions of the solvers behind the optimiser, for `--version` (wheelset/case/version.hpp):
// from their headers at build time, so that asking links neither (a program lists the ones it
// links: the job worker and `wheelset` Ceres, the optimisation worker and `wheelset-optimise`
// Ipopt; never both, README Licence).

#include "wheelset/case/version.hpp"

namespace wheelset::optimiser {

LibraryVersion ceresLibrary();
LibraryVersion ipoptLibrary();

}  // namespace wheelset::optimiser
