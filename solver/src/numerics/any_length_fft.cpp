#include "wheelset/numerics/any_length_fft.hpp"
#include "wheelset/numerics/cancellation.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <numbers>
#include <type_traits>
#include <unsupported/Eigen/FFT>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

using Fft = Eigen::FFT<double>;

// Eigen's kissfft keys its plans on an int (2 nfft + direction): lengths below 2^30.
constexpr std::size_t kMaxEigenLength = std::size_t{1} << 29;

// The smallest 2^a 3^b 5^c >= 2n - 1: the chirp kernel spans -(n - 1) .. n - 1, so a circular
// convolution of that length equals the linear one on the n outputs. kissfft has butterflies for
// 2, 3, 4 and 5; such a length lies within 4.2 % of 2n - 1 above 1e4 points (a power of two: up to
// 2 times), and costs no more per point than a power of two (measured, complex: 225 000 points
// 28.7 ns, 262 144 points 38 ns per point).
std::size_t convolutionLength(std::size_t n) {
  const std::size_t target = 2 * n - 1;
  std::size_t best = std::size_t{1} << 62;
  for (std::size_t p5 = 1; p5 < 2 * target; p5 *= 5) {
    for (std::size_t p35 = p5; p35 < 2 * target; p35 *= 3) {
      std::size_t m = p35;
      while (m < target) m *= 2;
      best = std::min(best, m);
    }
  }
  return best;
}

struct Plan {
  std::size_t n = 0;
  Fft fft;  // of length n (direct) or m (Bluestein); unscaled inverse
  std::size_t m = 0;  // Bluestein's convolution length; 0: Eigen's FFT directly
  std::vector<Complex> chirp;            // c[j] = e^{-i pi j^2 / n}, j = 0 .. n - 1
  std::vector<Complex> kernel_spectrum;  // FFT_m of conj c[l], l = -(n - 1) .. n - 1 wrapped, times 1/m

  explicit Plan(std::size_t length);
};

Plan::Plan(std::size_t length) : n(length) {
  fft.SetFlag(Fft::Unscaled);
  if (!usesBluestein(n)) {
    require(n <= kMaxEigenLength, "fft.length", static_cast<double>(n), "fft.length <= 2^29");
    return;
  }
  m = convolutionLength(n);
  require(m <= kMaxEigenLength, "fft.length", static_cast<double>(n),
          "Bluestein's convolution length <= 2^29 (fft.length up to about 2.6e8)");
  // The chirp's phase pi j^2 / n has period 2n in j^2: j^2 mod 2n in exact integers keeps the
  // angle below 2 pi with full precision however large j^2 / n grows (pi j^2 / n in floating
  // point, 5e4 rad at j = 16000, n = 16001, would carry an error of ~6e-12 rad). (j + 1)^2 =
  // j^2 + 2j + 1, reduced every step, cannot overflow.
  chirp.resize(n);
  const std::uint64_t two_n = 2 * static_cast<std::uint64_t>(n);
  std::uint64_t q = 0;  // j^2 mod 2n
  for (std::size_t j = 0; j < n; ++j) {
    chirp[j] = std::polar(1.0, -std::numbers::pi * static_cast<double>(q) / static_cast<double>(n));
    q += 2 * static_cast<std::uint64_t>(j) + 1;  // q < 2n and 2j + 1 < 2n: one subtraction reduces it
    if (q >= two_n) q -= two_n;
  }
  // The 1/m of the convolution's inverse FFT goes into the kernel (one rounding per element).
  const double inv_m = 1.0 / static_cast<double>(m);
  std::vector<Complex> kernel(m, Complex(0.0, 0.0));
  kernel[0] = std::conj(chirp[0]) * inv_m;
  for (std::size_t l = 1; l < n; ++l) kernel[l] = kernel[m - l] = std::conj(chirp[l]) * inv_m;
  fft.fwd(kernel_spectrum, kernel);
}

// The plans of the two lengths used last on this thread ([0] the most recent): bounded, and
// enough for a caller that alternates two lengths (the drive's load period and its record).
Plan& cachedPlan(std::size_t n) {
  thread_local std::array<std::unique_ptr<Plan>, 2> plans;
  if (!plans[0] || plans[0]->n != n) {
    std::swap(plans[0], plans[1]);
    if (!plans[0] || plans[0]->n != n) plans[0] = std::make_unique<Plan>(n);
  }
  return *plans[0];
}

// Bluestein: X[k] = c[k] sum_j (x[j] c[j]) conj(c[k - j]). The inverse is the conjugate of the
// forward transform of conj(x).
template <class Input>
void bluestein(Plan& p, const Input* x, Complex* out, bool inverse) {
  std::vector<Complex> a(p.m, Complex(0.0, 0.0)), spectrum;
  for (std::size_t j = 0; j < p.n; ++j) a[j] = (inverse ? std::conj(Complex(x[j])) : Complex(x[j])) * p.chirp[j];
  // A long record's transforms take up to a second each: a cancelled computation stops between them.
  checkCancelled("an FFT (Bluestein)");
  p.fft.fwd(spectrum, a);
  for (std::size_t i = 0; i < p.m; ++i) spectrum[i] *= p.kernel_spectrum[i];
  checkCancelled("an FFT (Bluestein)");
  p.fft.inv(a, spectrum);
  for (std::size_t k = 0; k < p.n; ++k) {
    const Complex v = a[k] * p.chirp[k];
    out[k] = inverse ? std::conj(v) : v;
  }
}

template <class Input>
std::vector<Complex> transform(const std::vector<Input>& x, bool inverse) {
  const std::size_t n = x.size();
  if (n <= 1) return std::vector<Complex>(x.begin(), x.end());  // the DFT of one sample is itself
  Plan& p = cachedPlan(n);
  std::vector<Complex> out;
  if (p.m == 0) {
    // Eigen's own calls: the real forward transform takes its packed half-length route.
    if constexpr (std::is_same_v<Input, Complex>) {
      if (inverse) {
        p.fft.inv(out, x);
        return out;
      }
    }
    p.fft.fwd(out, x);
    return out;
  }
  out.resize(n);
  bluestein(p, x.data(), out.data(), inverse);
  return out;
}

}  // namespace

std::size_t genericRadixSum(std::size_t n) {
  std::size_t sum = 0;
  for (std::size_t p = 2; p * p <= n; ++p) {
    while (n % p == 0) {
      if (p > 5) sum += p;
      n /= p;
    }
  }
  return n > 5 ? sum + n : sum;
}

bool usesBluestein(std::size_t n) { return genericRadixSum(n) > kMaxGenericRadixSum; }

std::vector<Complex> forwardDft(const std::vector<Complex>& x) { return transform(x, false); }
std::vector<Complex> forwardDft(const std::vector<double>& x) { return transform(x, false); }
std::vector<Complex> inverseDftUnscaled(const std::vector<Complex>& X) { return transform(X, true); }

}  // namespace wheelset
