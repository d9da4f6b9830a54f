#pragma once
// Hopf diagrams on the parallel evaluator: the damping-degree points are independent, so they
// are spread over the cores; the result is the same diagram as the serial hopfDiagram (each
// point in its own slot, the crossing located afterwards).

#include "wheelset/drive/drive_free_motion.hpp"

namespace wheelset::optimiser {

/// threads: 0 = all cores. A point that fails throws (the diagram needs every point).
HopfDiagram hopfDiagramParallel(const DriveModel& base, HopfParameter p, const std::vector<double>& degrees,
                                double creepage_ratio, const FreeMotionOptions& o = {}, int threads = 0);

}  // namespace wheelset::optimiser
