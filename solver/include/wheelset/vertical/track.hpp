#pragma once
// Track model of MODEL.md §3: each rail an infinite Euler–Bernoulli beam (EI_r, m_r per metre)
// on a two-layer, locally reacting foundation: rail pad (s_p) – distributed sleeper mass (m_s,
// no bending) – ballast (s_b), all per metre of rail. The two rails are uncoupled, so every
// quantity here is per rail.
//
// Damping is explicit in every result (TrackDamping):
//   hysteretic  s -> s (1 + i eta)       (frequency domain only; eta constant in frequency)
//   viscous     s -> s + i omega c       (c in N*s/m^2, given directly)
// Time convention: x(t) = Re{X e^{+i omega t}}. Valid to about 600–700 Hz: the continuous
// support cannot show the pinned-pinned mode of a discretely supported rail.

#include <optional>
#include <string_view>
#include <vector>

#include "wheelset/numerics/complex.hpp"
#include "wheelset/numerics/frequency_grid.hpp"
#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

enum class TrackDamping { kHysteretic, kViscous };
std::string_view toString(TrackDamping d);
/// Parses "hysteretic" or "viscous"; throws ValidationError naming `field`.
TrackDamping parseTrackDamping(std::string_view text, std::string_view field = "track.damping");

enum class PadPreset { kElastic, kRigid };
std::string_view toString(PadPreset p);
/// Parses "elastic" or "rigid"; throws ValidationError naming `field`.
PadPreset parsePadPreset(std::string_view text, std::string_view field = "track.pad");

/// Track parameters per rail and per metre of rail, SI units. Every model function calls
/// validate(). The loss factors are used for hysteretic damping, the viscous coefficients for
/// viscous damping; both sets are always present (and validated) so that switching `damping`
/// is a one-field change. The viscous coefficients are given directly; the usual choice
/// c = eta s / omega_ref (equal complex stiffness at one reference frequency) is made by
/// withViscousMatchedAt().
struct TrackParameters {
  double rail_mass_per_length_kg_m = 60.2;       // m_r > 0
  double rail_bending_stiffness_nm2 = 6.38e6;    // EI_r > 0
  double sleeper_mass_per_length_kg_m = 250.0;   // m_s > 0
  double pad_stiffness_n_m2 = 140e6;             // s_p > 0
  double pad_loss_factor = 0.25;                 // eta_p in [0, kMaxLossFactor]
  double ballast_stiffness_n_m2 = 83e6;          // s_b > 0
  double ballast_loss_factor = 1.0;              // eta_b in [0, kMaxLossFactor]
  double pad_damping_ns_m2 = 0.0;                // c_p >= 0 (viscous damping only)
  double ballast_damping_ns_m2 = 0.0;            // c_b >= 0 (viscous damping only)
  TrackDamping damping = TrackDamping::kHysteretic;

  /// Loss factors above 2 have no physical meaning for a pad or a ballast bed (eta = 2 is
  /// already a very heavily damped layer); 0 admits the undamped limit.
  static constexpr double kMaxLossFactor = 2.0;

  void validate() const;

  /// Reads rail.mass_per_length, rail.bending_stiffness, track.sleeper_mass_per_length,
  /// track.ballast_stiffness, track.ballast_loss_factor, track.pad_stiffness_<preset>,
  /// track.pad_loss_factor_<preset>. For viscous damping the coefficients are matched to the
  /// hysteretic ones at `viscous_match_hz` (default: the sleeper anti-resonance
  /// sqrt((s_p + s_b)/m_s)/2pi of the preset, 150 / 200 Hz for elastic / rigid pads, where the
  /// track's dynamics matter most for the wheelset), unless the table has the optional keys
  /// track.pad_damping_<preset> / track.ballast_damping (N*s/m^2, track_damping_keys.hpp): each
  /// present key replaces its matched coefficient.
  static TrackParameters fromTable(const ParameterTable& t, PadPreset preset, TrackDamping damping,
                                   std::optional<double> viscous_match_hz = std::nullopt);
  static TrackParameters reference(PadPreset preset, TrackDamping damping = TrackDamping::kHysteretic);

  /// Copy with damping = kViscous and c = eta s / (2 pi f_match) for pad and ballast, so the
  /// viscous and hysteretic complex stiffnesses are equal at f_match (f_match > 0, Hz).
  TrackParameters withViscousMatchedAt(double f_match_hz) const;

  /// Complex pad / ballast stiffness at circular frequency omega (rad/s, >= 0), N/m^2.
  Complex padStiffness(double omega_rad_s) const;
  Complex ballastStiffness(double omega_rad_s) const;
};

/// Foundation stiffness per metre seen by the rail (pad in series with sleeper mass on
/// ballast), N/m^2:  s_f = s_p (s_b - m_s omega^2) / (s_p + s_b - m_s omega^2).
/// At the undamped sleeper anti-resonance the denominator vanishes and s_f is infinite.
Complex foundationStiffness(const TrackParameters& p, double omega_rad_s);

/// Point receptance of the rail, displacement / force at the load point, m/N (complex).
///
/// Derivation. EI w'''' + (s_f - m_r omega^2) w = F delta(x). With k^4 = (m_r omega^2 - s_f)/EI
/// the homogeneous solutions are e^{-ikx}, e^{ikx}, e^{-kx}, e^{kx}. For x > 0 keep
/// w = A e^{-ikx} + B e^{-kx}; both decay (and e^{i(omega t - kx)} travels away from the load)
/// iff Re k > 0 and Im k < 0, i.e. k in the fourth quadrant. Symmetry w'(0) = 0 gives B = -iA;
/// the shear jump EI w'''(0+) = F/2 gives 2 i k^3 A = F/(2 EI), so
///   w(0)/F = A (1 - i)/F = -(1 + i) / (4 EI k^3).
/// Root choice: a passive foundation has Im s_f >= 0, hence Im k^4 <= 0 and
/// arg(k^4) in [-pi, 0]. Taking arg(k^4) in (-2 pi, 0] (std::arg's +pi mapped to -pi) and
/// k = |k^4|^{1/4} e^{i arg(k^4)/4} puts arg k in (-pi/2, 0]: the unique fourth-quadrant root,
/// continuous in omega through the rail-on-foundation resonance (where k^4 changes sign) and
/// with the correct zero-damping limits: below the resonance k^4 < 0, k = |k| e^{-i pi/4}
/// (both waves evanescent); above, k^4 > 0, k = |k| real (a propagating wave plus a near
/// field), the limit of any small damping. Static check: k^4 = -4 beta^4, k = beta (1 - i),
/// k^3 = -2 beta^3 (1 + i), alpha = 1/(8 EI beta^3) with beta^4 = s_f(0)/(4 EI).
/// At an undamped resonance (k = 0) the result is infinite; at the undamped sleeper
/// anti-resonance (s_f infinite) it is 0. omega >= 0 required.
Complex railReceptance(const TrackParameters& p, double omega_rad_s);
/// The same at every grid frequency (Hz): the parameters are validated once per grid, and the
/// lines are evaluated in vectorised blocks (the same arithmetic, hence the same values, as the
/// scalar call).
std::vector<Complex> railReceptance(const TrackParameters& p, const FrequencyGrid& grid);

/// The rail receptance of one track, validated once on construction: calls check only omega
/// (finite, >= 0). For frequency loops that evaluate one line at a time (the vertical model).
class RailReceptanceFunction {
 public:
  explicit RailReceptanceFunction(const TrackParameters& p);
  Complex operator()(double omega_rad_s) const;
  /// At n circular frequencies (>= 0) in vectorised blocks: the values of the call above.
  void operator()(const double* omega_rad_s, std::size_t n, Complex* out) const;
  const TrackParameters& parameters() const { return p_; }

 private:
  TrackParameters p_;
};

/// Characteristic frequencies of the track, Hz (closed forms, damping ignored).
struct TrackFrequencies {
  double rail_on_pad_hz = 0.0;             // sqrt(s_p / m_r)/2pi, sleeper blocked
  double sleeper_on_ballast_hz = 0.0;      // sqrt(s_b / (m_r + m_s))/2pi, rail and sleeper together
  double sleeper_antiresonance_hz = 0.0;   // sqrt((s_p + s_b)/m_s)/2pi: s_f infinite, |alpha| minimum
  double lower_cut_on_hz = 0.0;  // lower root of m_r omega^2 = s_f(omega): in-phase rail + sleeper
  double upper_cut_on_hz = 0.0;  // upper root: rail against sleeper; the undamped alpha is infinite
                                 // at both cut-on frequencies (k = 0), the peaks of |alpha|
};
TrackFrequencies characteristicFrequencies(const TrackParameters& p);

/// Frequency (Hz) of the largest (find_max) or smallest |alpha| in [f_lo, f_hi], by a scan of
/// `scan_points` log-spaced points followed by golden-section refinement to `tol_hz`.
/// 0 < f_lo < f_hi, scan_points >= 3, tol_hz > 0.
double findReceptanceExtremum(const TrackParameters& p, double f_lo_hz, double f_hi_hz,
                              bool find_max, int scan_points = 400, double tol_hz = 1e-4);

}  // namespace wheelset
