#pragma once
// A priori normwise error bound of the any-length DFT (wheelset/numerics/any_length_fft.hpp), for
// the tests' tolerances: ||X^ - X||_2 <= dftErrorBound(n) ||X||_2.
// Higham, Accuracy and Stability of Numerical Algorithms (2nd ed.), Thm 24.2: an FFT of depth
// log2(n) has a normwise relative error <= log2(n) eta (to first order), eta = mu + gamma_4 (sqrt 2
// + mu) with mu the twiddles' error; mu <= 2u (u = eps / 2: a cos or sin rounded once) gives
// eta < 8u = 4 eps. Bluestein chains three FFTs of length m (the kernel's, once per plan, and the
// convolution's two) and two products with the unit chirp (each <= gamma_2 + mu = 4u = 2 eps).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "wheelset/numerics/any_length_fft.hpp"

namespace wheelset {

inline double dftErrorBound(std::size_t n) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr double kStageEta = 4.0 * kEps;  // eta of one butterfly level (above)
  if (!usesBluestein(n)) return kStageEta * std::ceil(std::log2(static_cast<double>(std::max<std::size_t>(n, 2))));
  const double depth_m = std::ceil(std::log2(static_cast<double>(2 * n - 1)));  // m = 2^depth_m
  return 3.0 * kStageEta * depth_m + 2.0 * 2.0 * kEps;
}

}  // namespace wheelset
