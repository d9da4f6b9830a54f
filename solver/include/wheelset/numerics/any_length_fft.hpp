#pragma once
// The discrete Fourier transform of any length n in O(n log n):
//   forward  X[k] = sum_j x[j] e^{-2 pi i j k / n}
//   inverse  x[j] = sum_k X[k] e^{+2 pi i j k / n}   (unscaled: inverse(forward(x)) = n x)
//
// Eigen's FFT (kissfft) has butterflies for the factors 2, 3, 4 and 5; every other prime factor p
// is a generic stage of p complex multiply-adds per point (a record of 7 x 16001 samples: 1.8e9).
// So:
//  - n whose prime factors above 5 sum to at most kMaxGenericRadixSum: Eigen's FFT directly (the
//    same calls, and so the same bits, as before this unit existed);
//  - any other n: Bluestein's chirp-z algorithm, X[k] = c[k] sum_j (x[j] c[j]) conj(c[k - j])
//    with the chirp c[j] = e^{-i pi j^2 / n}, a circular convolution of a length m >= 2n - 1 with
//    no prime factor above 5, done by Eigen's FFT. Its error is that of three FFTs of length m.
// A plan (Eigen's twiddles; for Bluestein the chirp and the kernel's spectrum) is kept per
// thread for the two lengths used last: the drive's time domain alternates between its load
// period and its record.

#include <cstddef>
#include <vector>

#include "wheelset/numerics/complex.hpp"

namespace wheelset {

/// The largest sum of the prime factors above 5 (with multiplicity) for which Eigen's FFT is used
/// directly. Measured on the 2-core EPYC, time direct / Bluestein for real | complex input (real
/// input of a length divisible by 4 takes Eigen's packed half-length route), by that sum:
/// 7 (7 x 2^14) 0.06 | 0.15; 13 (13 x 2^14) 0.08 | 0.26; 31 (31 x 2^12) 0.29 | 0.53;
/// 42 (7^6) 0.71 | 1.01; 47 (47 x 2^11) 0.42 | 1.19; 52 (13^4) 1.01 | 1.01; 55 (11^5) 0.74 | 1.59;
/// 68 (17^4) 1.73 | 1.60. A generic stage costs about 2 ns per multiply-add and Bluestein
/// 100-400 ns per point (two FFTs of >= 2n points, out of cache for large n): they meet near 50.
inline constexpr std::size_t kMaxGenericRadixSum = 48;

/// Forward DFT of x, all n = x.size() bins (empty for an empty x).
std::vector<Complex> forwardDft(const std::vector<Complex>& x);
/// Forward DFT of a real x, all n bins (X[n - k] = conj X[k]).
std::vector<Complex> forwardDft(const std::vector<double>& x);
/// Unscaled inverse DFT of X, all n = X.size() samples.
std::vector<Complex> inverseDftUnscaled(const std::vector<Complex>& X);

/// The sum of the prime factors of n above 5, with multiplicity (0 for n <= 5): the multiply-adds
/// per point of kissfft's generic stages.
std::size_t genericRadixSum(std::size_t n);
/// True when length n goes through Bluestein's algorithm rather than Eigen's FFT directly.
bool usesBluestein(std::size_t n);

}  // namespace wheelset
