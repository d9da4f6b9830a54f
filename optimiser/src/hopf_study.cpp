#include "wheelset/optimiser/hopf_study.hpp"

#include <exception>
#include <stdexcept>

#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/parallel_for.hpp"

namespace wheelset::optimiser {

HopfDiagram hopfDiagramParallel(const DriveModel& base, HopfParameter p, const std::vector<double>& degrees,
                                double kappa, const FreeMotionOptions& o, int threads) {
  requireHopfDegrees(degrees);
  HopfDiagram d;
  d.parameter = p;
  d.creepage_ratio = kappa;
  d.speed_m_s = hopfSpeed(base, kappa);
  d.points.resize(degrees.size());
  // A point's failure is rethrown as it was thrown (a numerical failure stays one, not a
  // rejected degree), the first in degree order, saying which point.
  std::vector<std::exception_ptr> failures(degrees.size());
  const auto errors = parallelFor(degrees.size(), threads, [&](std::size_t k) {
    try {
      d.points[k] = hopfPoint(base, p, degrees[k], kappa, d.speed_m_s, o);
    } catch (const CancelledError&) {
      throw;
    } catch (...) {
      failures[k] = std::current_exception();
    }
  });
  for (std::size_t k = 0; k < failures.size(); ++k) {
    if (!failures[k]) continue;
    try {
      std::rethrow_exception(failures[k]);
    } catch (NumericalError& e) {
      e.addContext("Hopf point " + std::to_string(k + 1) + ", damping degree " + formatValue(degrees[k]));
      throw;
    }
  }
  for (std::size_t k = 0; k < errors.size(); ++k)
    if (!errors[k].empty()) throw std::runtime_error("Hopf point " + std::to_string(k + 1) + ": " + errors[k]);
  locateHopfCrossing(d);
  return d;
}

}  // namespace wheelset::optimiser
