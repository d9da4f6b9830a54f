#pragma once
// Rail roughness input of MODEL.md §4: a 1/3-octave level spectrum (short waves), the ERRI
// B176 PSD (long waves, track levelling), their conversion into a line spectrum in frequency at
// running speed V, and the seeded random phases of the lines.
//
// Line spectrum: uniform grid f_n = n df, n = 1 .. floor(f_max/df) (no line at 0 Hz: the mean
// is not roughness), one-sided amplitude a_n (m) per line, so that
//   r(t) = sum_n a_n cos(2 pi f_n t + phi_n)   and   variance = sum_n a_n^2 / 2.
// A line that no source covers (wavelength outside every band and the PSD range) keeps the
// grid uniform with amplitude 0.

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset {

/// Roughness level spectrum in 1/3-octave bands of wavelength, dB re 1 um (band rms
/// r = 1e-6 m * 10^(L/20)). Wavelengths (m) strictly monotone, in either direction (tables
/// usually list them decreasing); every value finite, wavelengths > 0; at least one band.
struct RoughnessSpectrum {
  std::vector<double> wavelength_m;  // band centre wavelengths, m
  std::vector<double> level_db;      // dB re 1 um
  std::string provenance;            // e.g. "CNOSSOS_M_dB from solver/data/roughness.csv"

  void validate() const;

  /// Parses CSV text in the format of solver/data/roughness.csv: '#' comment lines, a header
  /// whose first column is wavelength_mm, then one row per band; takes the column named
  /// `column` and skips rows whose cell in it is empty. Throws ValidationError naming
  /// "<origin>:<line> <column>" for a missing column, unparsable or non-finite cell, or a
  /// row of the wrong width; the result is validated.
  static RoughnessSpectrum parseCsv(std::string_view text, const std::string& column,
                                    const std::string& origin);
  /// The embedded solver/data/roughness.csv ("ISO3095_limit_dB", "CNOSSOS_E_dB", "CNOSSOS_M_dB").
  static RoughnessSpectrum reference(const std::string& column);

  /// Band rms amplitude of band i, m.
  double bandRms(std::size_t i) const;
};

/// ERRI B176 vertical-profile PSD, one-sided in wavenumber Omega (rad/m), m^2/(rad/m):
///   S(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2)).
/// Defaults: the low level. Valid for wavelengths min_wavelength_m .. max_wavelength_m.
struct ErriB176Psd {
  double a_v_m_rad = 4.032e-7;        // A_v > 0, m*rad
  double omega_c_rad_m = 0.8246;      // Omega_c > 0
  double omega_r_rad_m = 0.0206;      // Omega_r > 0
  double min_wavelength_m = 1.0;      // > 0
  double max_wavelength_m = 50.0;     // > min_wavelength_m

  void validate() const;
  double psd(double omega_rad_m) const;  // m^2/(rad/m), Omega >= 0
};

/// Uniform line grid f_n = n df, n = 1 .. floor(f_max/df + 1e-9): df > 0, f_max >= df, Hz.
struct LineGrid {
  // Far finer than any 1/3-octave spectrum needs, and bounded memory and time.
  static constexpr double kMaxLines = 1e6;
  double df_hz = 0.2;
  double f_max_hz = 1000.0;

  void validate() const;
  std::size_t size() const;
  std::vector<double> frequencies() const;
};

/// A roughness line spectrum at one running speed.
struct RoughnessLines {
  std::vector<double> frequency_hz;  // f_n = n df, n = 1..N
  std::vector<double> amplitude_m;   // one-sided amplitude a_n, m
  double speed_m_s = 0.0;
  double df_hz = 0.0;
  std::string provenance;

  /// Variance of the roughness carried by the lines, sum a^2/2, m^2.
  double variance() const;
};

/// Lines from the 1/3-octave bands at speed V: a band centred on lambda_c covers the wavelengths
/// lambda_c 2^(-1/6) .. lambda_c 2^(+1/6), i.e. f = V/lambda in [f_lo, f_hi); its rms r is spread
/// as S = r^2/(f_hi - f_lo), a = sqrt(2 S df). Tabulated centres are nominal (1600, 1250, ...
/// are not exactly 2^(1/3) apart), so exact edges would overlap or leave gaps; the edge between
/// two adjacent bands (centre ratio below sqrt 2) is therefore the geometric mean of their
/// centres (= lambda_c 2^(+-1/6) for exact 1/3-octave spacing, within 0.8 % for nominal ones),
/// and every line belongs to at most one band. Only lines with lambda <= max_wavelength_m are
/// filled. V > 0 (m/s).
RoughnessLines bandLines(const RoughnessSpectrum& s, double speed_m_s, const LineGrid& grid,
                         double max_wavelength_m = std::numeric_limits<double>::infinity());

/// Lines from the PSD at speed V: S_f(f) = S(Omega) dOmega/df = S(2 pi f/V) 2 pi/V (m^2/Hz),
/// a = sqrt(2 S_f df), for lines with min_exclusive_wavelength_m < lambda and lambda within
/// [psd.min_wavelength_m, psd.max_wavelength_m]. V > 0 (m/s).
RoughnessLines psdLines(const ErriB176Psd& psd, double speed_m_s, const LineGrid& grid,
                        double min_exclusive_wavelength_m = 0.0);

/// Combined excitation: the 1/3-octave bands for lambda <= seam_wavelength_m, the PSD for
/// lambda > seam_wavelength_m. Each line takes exactly one source (no double counting); the
/// band straddling the seam contributes only its lines on the short-wave side, at its own
/// spectral density, and the PSD fills the rest of that band.
struct RoughnessExcitation {
  RoughnessSpectrum bands;
  ErriB176Psd long_waves;
  double seam_wavelength_m = 2.0;  // > 0

  void validate() const;
  /// The reference excitation (lema.md): CNOSSOS-EU class M for 2 m .. 0.8 mm, ERRI B176 low
  /// level for wavelengths longer than 2 m (to 50 m).
  static RoughnessExcitation reference();

  /// Running speeds at which the excitation covers the vertical model's band of interest,
  /// kLowestVerticalFrequency_hz .. kHighestVerticalFrequency_hz, with tabulated wavelengths:
  /// V >= (shortest band edge) f_high, so the track's valid range is excited, and
  /// V <= (longest PSD wavelength) f_low, so the bogie modes are (reference: 0.50 .. 100 m/s).
  /// Outside it the lines leave the table and the responses would silently miss modes.
  struct SpeedRange {
    double min_m_s = 0, max_m_s = 0;
  };
  SpeedRange validSpeedRange() const;
  /// ValidationError naming `field` when V lies outside validSpeedRange().
  void requireSpeedInRange(double speed_m_s, std::string_view field = "speed") const;
};
/// Below the bogie bounce and roll (3.7 / 4.6 Hz), the vertical model's lowest modes.
inline constexpr double kLowestVerticalFrequency_hz = 2.0;
/// The track model's validity limit (MODEL.md §3: 600-700 Hz, no pinned-pinned mode).
inline constexpr double kHighestVerticalFrequency_hz = 700.0;
/// The combined lines at speed V; V must lie in e.validSpeedRange().
RoughnessLines roughnessLines(const RoughnessExcitation& e, double speed_m_s, const LineGrid& grid);

/// Random line phases. Draw: std::mt19937_64 seeded with `seed` (its output sequence is fixed
/// by the C++ standard); each 64-bit output x maps to phi = -pi + 2 pi (x >> 11) 2^-53, uniform
/// on [-pi, pi) on every platform. Rail 1 takes the first n outputs, rail 2 the next n
/// (independent), unless equal_on_both_rails, in which case rail 2 copies rail 1.
struct PhaseOptions {
  std::uint64_t seed = 0;
  bool equal_on_both_rails = false;
};
struct RailPhases {
  std::vector<double> rail1_rad;
  std::vector<double> rail2_rad;
};
/// Maps one 64-bit generator output to [-pi, pi) (the draw above).
double phaseFromBits(std::uint64_t bits);
RailPhases drawPhases(std::size_t n_lines, const PhaseOptions& options);

}  // namespace wheelset
