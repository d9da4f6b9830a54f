#pragma once
// Seeded Latin hypercube in [0, 1)^dims, identical on every platform (multi-start and studies).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wheelset::optimiser {

/// `count` points: each dimension's values fall one in each of `count` equal strata.
/// std::mt19937_64 with our own mapping to [0, 1) (the std distributions are not portable).
std::vector<std::vector<double>> latinHypercube(std::size_t count, std::size_t dims, std::uint64_t seed);

}  // namespace wheelset::optimiser
