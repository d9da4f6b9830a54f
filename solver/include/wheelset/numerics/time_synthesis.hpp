#pragma once
// Time series from a line spectrum (MODEL.md §4):
//   x(t_k) = mean + sum_n |Z_n| cos(2 pi f_n t_k + phi_n + arg Z_n),  t_k = k / fs, k = 0..N-1,
// i.e. x = mean + Re sum_n Z_n e^{i phi_n} e^{i 2 pi f_n t}. Z_n are complex line amplitudes
// (e.g. contact-force lines |dQ(f_n)| e^{i arg H(f_n)}), phi_n the random phases.
//
// Methods:
//  - kFft: when every line lies on an FFT bin of the record (f_n T = m_n integer, within
//    1e-6 of a bin), the spectrum X[m_n] = Z_n e^{i phi_n} is placed on the bins and one
//    unscaled inverse FFT of length N gives the series exactly (O(N log N) for any N:
//    numerics/any_length_fft.hpp). The record is then periodic with period 1/df.
//  - kPhasorRecursion: any line frequencies; each line is a phasor z <- z e^{i 2 pi f_n / fs}
//    advanced sample by sample (one complex multiply per line and sample, no cos calls), re-seeded
//    exactly every 256 samples so that rounding does not accumulate; lines are advanced in
//    groups of 8 within a cache-resident block. Still O(N_lines N) multiplies: 30 s at 10 kHz
//    with 5000 lines, two rails, takes ~4.5 s against ~70 ms for kFft (bench_roughness).
//  - kDirect: the sum of cosines (O(N_lines N) cos calls), for checking only.
//  - kAuto: kFft when the lines are on bins (whatever the factors of N), else kPhasorRecursion.

#include <vector>

#include "wheelset/numerics/complex.hpp"

namespace wheelset {

/// Sampling of a record: fs > 0 (Hz), duration T > 0 (s) with fs T an integer N >= 2 (within
/// 1e-9 relative); samples at t_k = k/fs, k = 0..N-1.
struct TimeGrid {
  double sample_rate_hz = 10000.0;
  double duration_s = 1.0;

  void validate() const;
  std::size_t samples() const;
};

enum class SynthesisMethod { kAuto, kFft, kPhasorRecursion, kDirect };

/// The series above. Lines: non-empty, equal sizes, frequencies finite, > 0 and strictly
/// increasing, the highest below fs/2 (no aliasing); amplitudes, phases, mean finite.
/// kFft throws ValidationError if a line is off the bins.
std::vector<double> synthesise(const std::vector<double>& frequency_hz, const std::vector<Complex>& amplitude,
                               const std::vector<double>& phase_rad, double mean, const TimeGrid& grid,
                               SynthesisMethod method = SynthesisMethod::kAuto);

/// True when every f_n T is within 1e-6 of an integer (the kFft condition).
bool linesOnFftBins(const std::vector<double>& frequency_hz, const TimeGrid& grid);

}  // namespace wheelset
