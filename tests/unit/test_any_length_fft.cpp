// The DFT of any length (numerics/any_length_fft.hpp): Bluestein against direct sums at prime and
// mixed lengths, Eigen's route kept bit for bit, round trips, Parseval, and the spectra built on
// it (a cosine on its bin, the dominant frequency of a prime-length record).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "dft_error_bound.hpp"
#include "wheelset/numerics/any_length_fft.hpp"
#include "wheelset/numerics/signal_analysis.hpp"

namespace wheelset {
namespace {

using LongComplex = std::complex<long double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The reference sums below are exact to ~n u_ld (u_ld = 2^-64): far below the bounds tested only
// with an extended long double (x86-64); with a 53-bit one they would be as inexact as the FFT.
static_assert(std::numeric_limits<long double>::digits >= 64, "the reference DFT needs extended precision");
// Error of those reference sums, relative to ||X||: n terms, each twiddle rounded once, in 64 bits.
double referenceError(std::size_t n) { return 4.0 * static_cast<double>(n) * std::ldexp(1.0, -64); }

std::vector<Complex> randomComplex(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<Complex> x(n);
  for (Complex& v : x) {
    const double re = static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5;  // [-0.5, 0.5), portable
    v = Complex(re, static_cast<double>(g() >> 11) * 0x1.0p-53 - 0.5);
  }
  return x;
}

// sum_j x[j] e^{sign 2 pi i j k / n} at the given bins, in long double, the twiddle of j k taken at
// (j k mod n) exactly in integers from a table of n twiddles.
std::vector<LongComplex> directDft(const std::vector<Complex>& x, int sign, const std::vector<std::size_t>& bins) {
  const std::size_t n = x.size();
  std::vector<LongComplex> w(n);
  for (std::size_t r = 0; r < n; ++r)
    w[r] = std::polar(1.0L, sign * 2.0L * std::numbers::pi_v<long double> * static_cast<long double>(r) / static_cast<long double>(n));
  std::vector<LongComplex> out;
  for (std::size_t k : bins) {
    LongComplex acc(0.0L, 0.0L);
    std::size_t r = 0;  // j k mod n
    for (std::size_t j = 0; j < n; ++j) {
      acc += LongComplex(x[j]) * w[r];
      r += k;
      if (r >= n) r -= n;
    }
    out.push_back(acc);
  }
  return out;
}

std::vector<std::size_t> allBins(std::size_t n) {
  std::vector<std::size_t> b(n);
  for (std::size_t k = 0; k < n; ++k) b[k] = k;
  return b;
}

double norm2(const std::vector<Complex>& x) {
  long double s = 0;
  for (const Complex& v : x) s += std::norm(LongComplex(v));
  return static_cast<double>(std::sqrt(s));
}

// ||got - ref|| / ||ref|| over all bins.
double relativeError(const std::vector<Complex>& got, const std::vector<LongComplex>& ref) {
  long double e = 0, r = 0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    e += std::norm(LongComplex(got[k]) - ref[k]);
    r += std::norm(ref[k]);
  }
  return static_cast<double>(std::sqrt(e / r));
}

void expectMatchesDirectSums(std::size_t n) {
  SCOPED_TRACE("n = " + std::to_string(n));
  const std::vector<Complex> x = randomComplex(n, n);
  const double tol = dftErrorBound(n) + referenceError(n);
  EXPECT_LE(relativeError(forwardDft(x), directDft(x, -1, allBins(n))), tol);
  EXPECT_LE(relativeError(inverseDftUnscaled(x), directDft(x, +1, allBins(n))), tol);
}

TEST(AnyLengthFft, LengthsGoToEigenOrBluesteinByTheirGenericRadices) {
  EXPECT_EQ(genericRadixSum(1), 0u);
  EXPECT_EQ(genericRadixSum(112000), 7u);        // 2^7 5^3 7: the record at the default step
  EXPECT_EQ(genericRadixSum(112007), 16008u);    // 7 x 16001: at 2.4999e-4 s
  EXPECT_EQ(genericRadixSum(7 * 7 * 11 * 13 * 64), 38u);
  EXPECT_EQ(genericRadixSum(16001), 16001u);
  EXPECT_FALSE(usesBluestein(112000));
  EXPECT_FALSE(usesBluestein(32000));
  EXPECT_FALSE(usesBluestein(47 * 2048));
  EXPECT_TRUE(usesBluestein(53 * 2048));
  EXPECT_TRUE(usesBluestein(112007));
  EXPECT_FALSE(usesBluestein(47));  // a prime below the limit: one generic stage
  EXPECT_TRUE(usesBluestein(53));
}

TEST(AnyLengthFft, PrimeLengthsMatchDirectSums) {
  // 2, 3 and 17 run on Eigen's stages (17 on its generic one), the others through Bluestein.
  for (std::size_t n : {2ul, 3ul, 17ul, 53ul, 257ul, 1009ul}) expectMatchesDirectSums(n);
}

TEST(AnyLengthFft, MixedLengthsMatchDirectSums) {
  // Eigen: 210 = 2 3 5 7, 143 = 11 13, 768 = 3 x 2^8; Bluestein: 629 = 17 37 (54 > 48),
  // 1590 = 2 3 5 53, 2018 = 2 x 1009.
  for (std::size_t n : {210ul, 143ul, 768ul, 629ul, 1590ul, 2018ul}) expectMatchesDirectSums(n);
}

TEST(AnyLengthFft, LargePrimeLengthsMatchDirectSumsAtSampledBins) {
  // 16001 (the steps per period at 2.4999e-4 s) and 32002 (its load samples): a direct sum over
  // every bin would cost n^2, so 64 bins spread over the spectrum plus its ends. FFT round-off is
  // spread evenly over the bins, so each bin is held to the normwise bound times the rms bin
  // magnitude ||X|| / sqrt(n) = ||x||. A chirp angle pi j^2 / n formed in floating point would err
  // by ~6e-12 rad at j = 16000 and fail this by two orders (tried: 140-350 times the tolerance).
  for (std::size_t n : {16001ul, 32002ul}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    ASSERT_TRUE(usesBluestein(n));
    const std::vector<Complex> x = randomComplex(n, 7);
    std::vector<std::size_t> bins = {0, 1, 2, n / 2, n / 2 + 1, n - 2, n - 1};
    for (std::size_t i = 1; i <= 64; ++i) bins.push_back(i * (n - 1) / 65 + i % 7);
    const double tol = (dftErrorBound(n) + referenceError(n)) * norm2(x);
    for (int sign : {-1, +1}) {
      const std::vector<Complex> got = sign < 0 ? forwardDft(x) : inverseDftUnscaled(x);
      const std::vector<LongComplex> ref = directDft(x, sign, bins);
      for (std::size_t i = 0; i < bins.size(); ++i)
        EXPECT_LE(std::abs(LongComplex(got[bins[i]]) - ref[i]), tol) << "bin " << bins[i] << " sign " << sign;
    }
  }
}

TEST(AnyLengthFft, EigenRouteIsEigenBitForBit) {
  // Smooth lengths keep Eigen's own results (the default step's figures stay as they were).
  const std::size_t n = 112000;
  const std::vector<Complex> z = randomComplex(n, 3);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = z[k].real();
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<Complex> expected;
  fft.fwd(expected, x);
  EXPECT_EQ(forwardDft(x), expected);
  fft.fwd(expected, z);
  EXPECT_EQ(forwardDft(z), expected);
  fft.inv(expected, z);
  EXPECT_EQ(inverseDftUnscaled(z), expected);
}

TEST(AnyLengthFft, ForwardThenInverseGivesNTimesTheInput) {
  for (std::size_t n : {1ul, 1009ul, 16001ul, 112000ul, 112007ul}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<Complex> x = randomComplex(n, 11);
    const std::vector<Complex> back = inverseDftUnscaled(forwardDft(x));
    long double e = 0;
    for (std::size_t k = 0; k < n; ++k) e += std::norm(LongComplex(back[k]) / static_cast<long double>(n) - LongComplex(x[k]));
    // Two transforms, each within the bound; 1/n scaling in long double adds nothing.
    const double kRoundTrip = 2.0 * dftErrorBound(n);
    EXPECT_LE(static_cast<double>(std::sqrt(e)), kRoundTrip * norm2(x));
  }
}

TEST(AnyLengthFft, ParsevalHoldsAtLargeLengths) {
  for (std::size_t n : {16001ul, 112007ul, 112000ul}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<Complex> x = randomComplex(n, 5);
    const double energy = norm2(x) * norm2(x);
    const double spectral = norm2(forwardDft(x)) * norm2(forwardDft(x)) / static_cast<double>(n);
    // ||X^|| = ||X|| (1 +- bound), squared: 1 +- 2 bound (+ the two norms' own rounding).
    const double kParseval = 2.0 * dftErrorBound(n) + 4.0 * kEps;
    EXPECT_NEAR(spectral, energy, kParseval * energy);
  }
}

TEST(AnyLengthFft, RealInputSpectrumIsHermitianAndMatchesTheComplexOne) {
  const std::size_t n = 16001;
  const std::vector<Complex> z = randomComplex(n, 13);
  std::vector<double> x(n);
  std::vector<Complex> xc(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = z[k].real(), xc[k] = Complex(x[k], 0.0);
  const std::vector<Complex> from_real = forwardDft(x), from_complex = forwardDft(xc);
  ASSERT_EQ(from_real.size(), n);
  // Both routes within the bound of the exact spectrum, which is Hermitian.
  const double tol = 2.0 * dftErrorBound(n) * norm2(xc);
  for (std::size_t k = 1; k < n; ++k) {
    EXPECT_LE(std::abs(from_real[k] - from_complex[k]), tol) << k;
    EXPECT_LE(std::abs(from_real[k] - std::conj(from_real[n - k])), tol) << k;
  }
}

TEST(AnyLengthFft, CosineOnItsBinShowsItsAmplitude) {
  // A 28 s record (the drive's) of a mean and a 22.5 Hz cosine at the smooth and the non-smooth
  // record length: the amplitude at its bin, the mean at 0 Hz, nothing elsewhere.
  constexpr double kRecordS = 28.0, kMean = 1000.0, kAmplitude = 50.0, kPhaseRad = 0.7, kLineHz = 22.5;
  for (std::size_t n : {112000ul, 112007ul}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const double fs_hz = static_cast<double>(n) / kRecordS;
    const auto bin = static_cast<std::size_t>(std::llround(kLineHz * kRecordS));
    std::vector<double> x(n);
    std::size_t r = 0;  // bin j mod n: the angle exact in integers
    for (std::size_t j = 0; j < n; ++j) {
      x[j] = kMean + kAmplitude * std::cos(2.0 * std::numbers::pi * static_cast<double>(r) / static_cast<double>(n) + kPhaseRad);
      r = (r + bin) % n;
    }
    const AmplitudeSpectrum s = amplitudeSpectrum(x, fs_hz);
    // Per bin: the bound times ||x|| (round-off spread evenly over the bins, as above) plus the
    // samples' own rounding (eps ||x||), times 2/n for the one-sided amplitude.
    const double rms = std::sqrt(kMean * kMean + kAmplitude * kAmplitude / 2.0);
    const double tol = 2.0 * (dftErrorBound(n) + kEps) * rms * std::sqrt(static_cast<double>(n)) / static_cast<double>(n);
    EXPECT_NEAR(s.frequency_hz[bin], kLineHz, 4.0 * kEps * kLineHz);  // k fs / n: two roundings
    EXPECT_NEAR(s.amplitude[bin], kAmplitude, tol);
    EXPECT_NEAR(s.amplitude[0], kMean, tol);
    double elsewhere = 0.0;
    for (std::size_t k = 1; k < s.amplitude.size(); ++k)
      if (k != bin) elsewhere = std::max(elsewhere, s.amplitude[k]);
    EXPECT_LE(elsewhere, tol);
  }
}

TEST(AnyLengthFft, DominantFrequencyOfAPrimeLengthRecord) {
  // An off-bin cosine, 1009 samples (its 4x zero padding, 4036 = 4 x 1009, goes through
  // Bluestein) and 1008 (Eigen): the Hann-windowed, log-parabolic peak estimate either way.
  constexpr double kFsHz = 100.0, kLineHz = 12.34;
  for (std::size_t n : {1008ul, 1009ul}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = std::cos(2.0 * std::numbers::pi * kLineHz * static_cast<double>(k) / kFsHz + 0.3);
    // The log-parabola through 3 samples of the Hann main lobe 1/4 bin apart is biased by its
    // quartic term, well under 1 % of the padded spacing; the round-off is far smaller.
    const double kPeakBias = 0.01 * kFsHz / (4.0 * static_cast<double>(n));
    EXPECT_NEAR(dominantFrequency(x, kFsHz), kLineHz, kPeakBias);
  }
}

}  // namespace
}  // namespace wheelset
