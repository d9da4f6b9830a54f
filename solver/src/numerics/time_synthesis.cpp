#include "wheelset/numerics/time_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "wheelset/numerics/any_length_fft.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

namespace {
constexpr double kBinTolerance = 1e-6;  // |f T - m| for a line to count as on bin m
constexpr std::size_t kReseedEvery = 256;  // phasor recursion: exact re-seed interval, samples
constexpr std::size_t kGroup = 8;  // phasor recursion: lines advanced together

// 2 pi * fractional part of (f t): keeps the phase argument small for long records.
double cyclePhase(double f_hz, double t_s) {
  const double c = f_hz * t_s;
  return 2.0 * pi * (c - std::floor(c));
}
}  // namespace

void TimeGrid::validate() const {
  requirePositive("time.sample_rate", sample_rate_hz);
  requirePositive("time.duration", duration_s);
  const double n = sample_rate_hz * duration_s;
  require(std::abs(n - std::round(n)) <= 1e-9 * n, "time.duration", duration_s,
          "time.sample_rate * time.duration is an integer number of samples");
  require(std::round(n) >= 2.0, "time.duration", duration_s, "at least 2 samples");
  // 1e8 samples (0.8 GB per series) bounds the memory of one record on a 24 GiB machine.
  require(n <= 1e8, "time.duration", duration_s, "time.sample_rate * time.duration <= 1e8 samples");
}

std::size_t TimeGrid::samples() const {
  validate();
  return static_cast<std::size_t>(std::llround(sample_rate_hz * duration_s));
}

bool linesOnFftBins(const std::vector<double>& f, const TimeGrid& grid) {
  grid.validate();
  for (double fi : f) {
    const double m = fi * grid.duration_s;
    if (std::abs(m - std::round(m)) > kBinTolerance) return false;
  }
  return true;
}

std::vector<double> synthesise(const std::vector<double>& f, const std::vector<Complex>& z,
                               const std::vector<double>& phase, double mean, const TimeGrid& grid,
                               SynthesisMethod method) {
  const std::size_t n = grid.samples();
  const double fs = grid.sample_rate_hz;
  require(!f.empty(), "lines.frequency", 0.0, "at least one line");
  require(z.size() == f.size(), "lines.amplitude", static_cast<double>(z.size()),
          "as many amplitudes as frequencies (" + std::to_string(f.size()) + ")");
  require(phase.size() == f.size(), "lines.phase", static_cast<double>(phase.size()),
          "as many phases as frequencies (" + std::to_string(f.size()) + ")");
  for (std::size_t i = 0; i < f.size(); ++i) {
    // The checks' field names are built only for a line that fails (a name per line per call
    // was a tenth of a start-up's time, which synthesises a record every 4 s).
    const bool ok = std::isfinite(f[i]) && f[i] > 0 && (i == 0 || f[i - 1] < f[i]) && std::isfinite(z[i].real()) &&
                    std::isfinite(z[i].imag()) && std::isfinite(phase[i]);
    if (ok) continue;
    requirePositive(indexedField("lines.frequency", i), f[i]);
    if (i > 0) requireLess(indexedField("lines.frequency", i - 1), f[i - 1], indexedField("lines.frequency", i), f[i]);
    requireFinite(indexedField("lines.amplitude", i) + ".real", z[i].real());
    requireFinite(indexedField("lines.amplitude", i) + ".imag", z[i].imag());
    requireFinite(indexedField("lines.phase", i), phase[i]);
  }
  requireLess(indexedField("lines.frequency", f.size() - 1), f.back(), "time.sample_rate / 2", fs / 2);
  requireFinite("mean", mean);

  const bool on_bins = linesOnFftBins(f, grid);
  if (method == SynthesisMethod::kAuto) {
    method = on_bins ? SynthesisMethod::kFft : SynthesisMethod::kPhasorRecursion;
  }
  std::vector<double> x(n, mean);
  switch (method) {
    case SynthesisMethod::kFft: {
      require(on_bins, "lines.frequency", f.front(),
              "every line on an FFT bin (lines.frequency * time.duration integer) for the FFT method");
      std::vector<Complex> spectrum(n, Complex(0.0, 0.0));
      for (std::size_t i = 0; i < f.size(); ++i) {
        const auto m = static_cast<std::size_t>(std::llround(f[i] * grid.duration_s));
        spectrum[m] += z[i] * std::polar(1.0, phase[i]);
      }
      const std::vector<Complex> series = inverseDftUnscaled(spectrum);  // sum_m X[m] e^{+2 pi i m k / N}
      for (std::size_t k = 0; k < n; ++k) x[k] += series[k].real();
      break;
    }
    case SynthesisMethod::kPhasorRecursion: {
      // Block-major: a block of kReseedEvery samples stays in L1 while every line adds into it.
      // Per line and block one exact seed (polar), then one complex rotation per sample,
      // written out in real arithmetic (std::complex's operator* carries NaN/inf recovery).
      std::vector<double> mag(f.size()), psi(f.size()), rot_re(f.size()), rot_im(f.size());
      for (std::size_t i = 0; i < f.size(); ++i) {
        mag[i] = std::abs(z[i]);
        psi[i] = phase[i] + std::arg(z[i]);
        rot_re[i] = std::cos(2.0 * pi * f[i] / fs);
        rot_im[i] = std::sin(2.0 * pi * f[i] / fs);
      }
      for (std::size_t k0 = 0; k0 < n; k0 += kReseedEvery) {
        const std::size_t k1 = std::min(n, k0 + kReseedEvery);
        double* block = x.data() + k0;
        const std::size_t len = k1 - k0;
        // Lines in groups of kGroup: independent recursions interleave (no latency chain).
        for (std::size_t i0 = 0; i0 < f.size(); i0 += kGroup) {
          double re[kGroup] = {}, im[kGroup] = {}, cr[kGroup] = {}, ci[kGroup] = {};
          for (std::size_t g = 0; g < kGroup && i0 + g < f.size(); ++g) {
            const std::size_t i = i0 + g;
            const double start = psi[i] + cyclePhase(f[i], static_cast<double>(k0) / fs);
            re[g] = mag[i] * std::cos(start);
            im[g] = mag[i] * std::sin(start);
            cr[g] = rot_re[i];
            ci[g] = rot_im[i];
          }
          for (std::size_t k = 0; k < len; ++k) {
            double sum = 0.0;
            for (std::size_t g = 0; g < kGroup; ++g) {
              sum += re[g];
              const double t = re[g] * cr[g] - im[g] * ci[g];
              im[g] = re[g] * ci[g] + im[g] * cr[g];
              re[g] = t;
            }
            block[k] += sum;
          }
        }
      }
      break;
    }
    case SynthesisMethod::kDirect:
    case SynthesisMethod::kAuto: {
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double mag = std::abs(z[i]);
        const double psi = phase[i] + std::arg(z[i]);
        for (std::size_t k = 0; k < n; ++k) x[k] += mag * std::cos(cyclePhase(f[i], static_cast<double>(k) / fs) + psi);
      }
      break;
    }
  }
  return x;
}

}  // namespace wheelset
