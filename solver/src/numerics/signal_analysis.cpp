#include "wheelset/numerics/signal_analysis.hpp"

#include <cmath>
#include <complex>
#include <numbers>

#include "wheelset/numerics/any_length_fft.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

double rmsVariation(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return x.empty() ? 0.0 : std::sqrt(s / static_cast<double>(x.size()));
}

AmplitudeSpectrum amplitudeSpectrum(const std::vector<double>& x, double fs) {
  requirePositive("sample_rate", fs);
  require(x.size() >= 2, "signal.samples", static_cast<double>(x.size()), "at least 2 samples");
  // Any record length in O(n log n), the plan cached per thread: the channels of one record share it.
  const std::vector<Complex> spec = forwardDft(x);
  const std::size_t n = x.size();
  AmplitudeSpectrum a;
  a.frequency_hz.resize(n / 2 + 1);
  a.amplitude.resize(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    a.frequency_hz[k] = static_cast<double>(k) * fs / static_cast<double>(n);
    const double scale = (k == 0 || 2 * k == n) ? 1.0 : 2.0;
    // |X| as sqrt(re^2 + im^2) rather than hypot: the bins are far from overflow, and hypot's
    // scaling costs more than the rest of the loop.
    a.amplitude[k] = scale * std::sqrt(std::norm(spec[k])) / static_cast<double>(n);
  }
  return a;
}

double dominantFrequency(const std::vector<double>& x, double fs, double f_min) {
  if (x.size() < 8) return 0.0;
  const double m = mean(x);
  const std::size_t n = x.size(), padded = 4 * n;
  std::vector<double> w(padded, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    w[k] = (x[k] - m) * 0.5 * (1 - std::cos(2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n - 1)));
  const std::vector<Complex> spec = forwardDft(w);
  const double df = fs / static_cast<double>(padded);
  std::size_t best = 0;
  double best_mag = 0;
  for (std::size_t k = std::max<std::size_t>(1, static_cast<std::size_t>(f_min / df)); k + 1 < padded / 2; ++k)
    if (std::abs(spec[k]) > best_mag) best_mag = std::abs(spec[k]), best = k;
  if (best == 0 || best_mag == 0) return 0.0;
  const double a = std::log(std::abs(spec[best - 1]) + 1e-300), b = std::log(best_mag),
               c = std::log(std::abs(spec[best + 1]) + 1e-300);
  const double shift = 0.5 * (a - c) / (a - 2 * b + c);
  return (static_cast<double>(best) + (std::isfinite(shift) ? shift : 0.0)) * df;
}

}  // namespace wheelset
