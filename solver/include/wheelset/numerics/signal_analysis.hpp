#pragma once
// Analysis of sampled signals: one-sided amplitude spectra, RMS about the mean, and the
// dominant frequency of an oscillation.

#include <vector>

namespace wheelset {

double mean(const std::vector<double>& x);
/// RMS of x about its mean.
double rmsVariation(const std::vector<double>& x);

struct AmplitudeSpectrum {
  std::vector<double> frequency_hz;  // k / T, k = 0 .. N/2
  std::vector<double> amplitude;     // one-sided: a cosine of amplitude a shows a at its bin
};
/// FFT of the record (rectangular window: exact for lines on the bins), sample rate fs > 0.
AmplitudeSpectrum amplitudeSpectrum(const std::vector<double>& x, double sample_rate_hz);

/// Frequency of the largest spectral peak above f_min (Hann window, 4x zero padding, parabolic
/// interpolation of the log magnitude); 0 for a constant or too short signal.
double dominantFrequency(const std::vector<double>& x, double sample_rate_hz, double f_min_hz = 1.0);

}  // namespace wheelset
