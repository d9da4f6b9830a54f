// Seeded Latin hypercube for multi-start, identical on every platform: std::mt19937_64 is fully
// specified by the standard, its distributions are not, so the mapping to [0, 1) is ours.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "wheelset/optimiser/latin_hypercube.hpp"

namespace wheelset::optimiser {
namespace {

// The top 53 bits as a double in [0, 1): exact, no rounding up to 1.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::size_t uniformIndex(std::mt19937_64& rng, std::size_t count) {
  return std::min(static_cast<std::size_t>(uniform01(rng) * static_cast<double>(count)), count - 1);
}

}  // namespace

std::vector<std::vector<double>> latinHypercube(std::size_t count, std::size_t dims, std::uint64_t seed) {
  std::vector<std::vector<double>> points(count, std::vector<double>(dims));
  if (count == 0) return points;
  std::mt19937_64 rng(seed);
  for (std::size_t d = 0; d < dims; ++d) {
    std::vector<std::size_t> strata(count);
    std::iota(strata.begin(), strata.end(), std::size_t{0});
    for (std::size_t i = count - 1; i > 0; --i) std::swap(strata[i], strata[uniformIndex(rng, i + 1)]);  // Fisher-Yates
    for (std::size_t s = 0; s < count; ++s) {
      const double u = (static_cast<double>(strata[s]) + uniform01(rng)) / static_cast<double>(count);
      points[s][d] = std::min(u, std::nextafter(1.0, 0.0));
    }
  }
  return points;
}

}  // namespace wheelset::optimiser
