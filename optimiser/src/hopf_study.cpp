#include "wheelset/optimiser/hopf_study.hpp"

#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

HopfDiagram hopfDiagramParallel(const DriveModel& base, HopfParameter p, const std::vector<double>& degrees,
                                double kappa, const FreeMotionOptions& o, int threads) {
  requireHopfDegrees(degrees);
  HopfDiagram d;
  d.parameter = p;
  d.creepage_ratio = kappa;
  d.speed_m_s = hopfSpeed(base, kappa);
  d.points.resize(degrees.size());
  const auto errors =
      parallelFor(degrees.size(), threads, [&](std::size_t k) { d.points[k] = hopfPoint(base, p, degrees[k], kappa, d.speed_m_s, o); });
  for (std::size_t k = 0; k < errors.size(); ++k)
    if (!errors[k].empty())
      throw ValidationError(indexedField("hopf.degrees", k), formatValue(degrees[k]), "the point evaluates: " + errors[k]);
  locateHopfCrossing(d);
  return d;
}

}  // namespace wheelset::optimiser
