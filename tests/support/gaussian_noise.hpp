#pragma once
// Standard normal deviates by Box–Muller on mt19937_64: the same on every platform, which
// std::normal_distribution is not (synthetic measurement noise in the identification tests).

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace wheelset {

class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : gen_(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(gen_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(gen_() >> 11) * 0x1.0p-53;          // [0, 1)
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace wheelset
