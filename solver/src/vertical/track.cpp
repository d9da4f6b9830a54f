#include "wheelset/vertical/track.hpp"

#include "wheelset/numerics/extremum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "wheelset/numerics/validation.hpp"
#include "wheelset/vertical/track_damping_keys.hpp"

namespace wheelset {

using std::numbers::pi;

std::string_view toString(TrackDamping d) {
  switch (d) {
    case TrackDamping::kHysteretic: return "hysteretic";
    case TrackDamping::kViscous: return "viscous";
  }
  return "?";
}

TrackDamping parseTrackDamping(std::string_view text, std::string_view field) {
  if (text == "hysteretic") return TrackDamping::kHysteretic;
  if (text == "viscous") return TrackDamping::kViscous;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'",
                        std::string(field) + " is one of hysteretic, viscous");
}

std::string_view toString(PadPreset p) {
  switch (p) {
    case PadPreset::kElastic: return "elastic";
    case PadPreset::kRigid: return "rigid";
  }
  return "?";
}

PadPreset parsePadPreset(std::string_view text, std::string_view field) {
  if (text == "elastic") return PadPreset::kElastic;
  if (text == "rigid") return PadPreset::kRigid;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'",
                        std::string(field) + " is one of elastic, rigid");
}

void TrackParameters::validate() const {
  requirePositive("track.rail_mass_per_length", rail_mass_per_length_kg_m);
  requirePositive("track.rail_bending_stiffness", rail_bending_stiffness_nm2);
  requirePositive("track.sleeper_mass_per_length", sleeper_mass_per_length_kg_m);
  requirePositive("track.pad_stiffness", pad_stiffness_n_m2);
  requireInClosedRange("track.pad_loss_factor", pad_loss_factor, 0.0, kMaxLossFactor);
  requirePositive("track.ballast_stiffness", ballast_stiffness_n_m2);
  requireInClosedRange("track.ballast_loss_factor", ballast_loss_factor, 0.0, kMaxLossFactor);
  requireNonNegative("track.pad_damping", pad_damping_ns_m2);
  requireNonNegative("track.ballast_damping", ballast_damping_ns_m2);
  require(damping == TrackDamping::kHysteretic || damping == TrackDamping::kViscous,
          "track.damping", static_cast<double>(static_cast<int>(damping)),
          "track.damping is hysteretic or viscous");
}

TrackParameters TrackParameters::fromTable(const ParameterTable& t, PadPreset preset,
                                           TrackDamping damping,
                                           std::optional<double> viscous_match_hz) {
  TrackParameters p;
  p.rail_mass_per_length_kg_m = t.get("rail.mass_per_length", "kg/m");
  p.rail_bending_stiffness_nm2 = t.get("rail.bending_stiffness", "N*m^2");
  p.sleeper_mass_per_length_kg_m = t.get("track.sleeper_mass_per_length", "kg/m");
  p.ballast_stiffness_n_m2 = t.get("track.ballast_stiffness", "N/m^2");
  p.ballast_loss_factor = t.get("track.ballast_loss_factor", "1");
  const std::string suffix(toString(preset));
  p.pad_stiffness_n_m2 = t.get("track.pad_stiffness_" + suffix, "N/m^2");
  p.pad_loss_factor = t.get("track.pad_loss_factor_" + suffix, "1");
  p.damping = TrackDamping::kHysteretic;
  p.validate();
  // The optional viscous keys are read (validated) whatever the damping, used for viscous only.
  const std::optional<double> pad_c = viscousDampingFromTable(t, padDampingKey(preset));
  const std::optional<double> ballast_c = viscousDampingFromTable(t, kBallastDampingKey);
  if (damping == TrackDamping::kViscous) {
    const double f_match =
        viscous_match_hz ? *viscous_match_hz : characteristicFrequencies(p).sleeper_antiresonance_hz;
    p = p.withViscousMatchedAt(f_match);
    if (pad_c) p.pad_damping_ns_m2 = *pad_c;
    if (ballast_c) p.ballast_damping_ns_m2 = *ballast_c;
  }
  return p;
}

TrackParameters TrackParameters::reference(PadPreset preset, TrackDamping damping) {
  return fromTable(ParameterTable::reference(), preset, damping);
}

TrackParameters TrackParameters::withViscousMatchedAt(double f_match_hz) const {
  validate();
  requirePositive("track.viscous_match_frequency", f_match_hz);
  TrackParameters p = *this;
  const double omega = 2.0 * pi * f_match_hz;
  p.pad_damping_ns_m2 = pad_loss_factor * pad_stiffness_n_m2 / omega;
  p.ballast_damping_ns_m2 = ballast_loss_factor * ballast_stiffness_n_m2 / omega;
  p.damping = TrackDamping::kViscous;
  return p;
}

namespace {
Complex dampedStiffness(TrackDamping d, double s, double eta, double c, double omega) {
  return d == TrackDamping::kHysteretic ? Complex(s, s * eta) : Complex(s, omega * c);
}
}  // namespace

Complex TrackParameters::padStiffness(double omega_rad_s) const {
  return dampedStiffness(damping, pad_stiffness_n_m2, pad_loss_factor, pad_damping_ns_m2, omega_rad_s);
}

Complex TrackParameters::ballastStiffness(double omega_rad_s) const {
  return dampedStiffness(damping, ballast_stiffness_n_m2, ballast_loss_factor, ballast_damping_ns_m2,
                         omega_rad_s);
}

namespace {

// s_f without validation; returns inf (real) when the denominator vanishes exactly.
Complex foundationUnchecked(const TrackParameters& p, double omega) {
  const Complex sp = p.padStiffness(omega);
  const Complex lower = p.ballastStiffness(omega) - p.sleeper_mass_per_length_kg_m * omega * omega;
  const Complex den = sp + lower;
  if (den == Complex(0.0, 0.0)) return {std::numeric_limits<double>::infinity(), 0.0};
  return sp * lower / den;
}

// The reference route (polar form, every special case explicit). The fast route below
// falls back to it for the lines it cannot take: the undamped sleeper anti-resonance and
// cut-on frequencies, and magnitudes outside its squared range.
Complex receptanceByPolarForm(const TrackParameters& p, double omega) {
  const Complex sf = foundationUnchecked(p, omega);
  if (std::isinf(sf.real())) return {0.0, 0.0};  // undamped sleeper anti-resonance: rail blocked
  const double ei = p.rail_bending_stiffness_nm2;
  const Complex k4 = (p.rail_mass_per_length_kg_m * omega * omega - sf) / ei;
  const double mag = std::abs(k4);
  if (mag == 0.0) {
    const double inf = std::numeric_limits<double>::infinity();
    return {inf, inf};  // undamped cut-on: no decaying solution
  }
  double phase = std::arg(k4);      // (-pi, pi]
  if (phase > 0.0) phase -= 2.0 * pi;  // (-2 pi, 0]: +pi (undamped, below cut-on) -> -pi
  const double arg_k = phase / 4.0;    // (-pi/2, 0]: fourth quadrant
  const Complex k3 = std::polar(std::pow(mag, 0.75), 3.0 * arg_k);
  return Complex(-1.0, -1.0) / (4.0 * ei * k3);
}

// ---- fast route: the same closed form in real arithmetic, no transcendental calls ----------
// k = (k^4)^(1/4) by two square roots instead of arg/pow/polar: first the root s of k^4 with
// Im s <= 0 (arg s = arg(k^4)/2 with arg(k^4) in (-2 pi, 0], the branch of the polar form),
// then the principal root of s (arg k in (-pi/2, 0]: the fourth quadrant). The receptance is
// then -(1 + i) / (4 EI k^3) = -(1 + i) k conj(k^4) / (4 EI |k^4|^2): one division.
// One loop over the lines for the grid and the scalar route alike (same bits), without
// branches so that it vectorises: compiled for AVX2 and for the baseline x86-64, the better one
// chosen at load time (target_clones), with -fno-math-errno for this file (solver/CMakeLists).

// Squared magnitudes (|den|^2, |k^4|^2) inside this range are computed without overflow or
// loss to underflow; lines outside it (no physical track comes near) take the polar form.
constexpr double kMinSquaredNorm = 1e-280, kMaxSquaredNorm = 1e280;

struct TrackConstants {
  // Imaginary parts of the pad and ballast stiffness as c omega + s eta: one of the two terms
  // is zero (viscous: eta term 0; hysteretic: c term 0), so the sum is exact and branch-free.
  double pad_re, pad_c, pad_eta_s, ballast_re, ballast_c, ballast_eta_s, sleeper_mass, rail_mass, inv_ei, ei;
  explicit TrackConstants(const TrackParameters& p) {
    const bool hysteretic = p.damping == TrackDamping::kHysteretic;
    pad_re = p.pad_stiffness_n_m2;
    pad_c = hysteretic ? 0.0 : p.pad_damping_ns_m2;
    pad_eta_s = hysteretic ? p.pad_stiffness_n_m2 * p.pad_loss_factor : 0.0;
    ballast_re = p.ballast_stiffness_n_m2;
    ballast_c = hysteretic ? 0.0 : p.ballast_damping_ns_m2;
    ballast_eta_s = hysteretic ? p.ballast_stiffness_n_m2 * p.ballast_loss_factor : 0.0;
    sleeper_mass = p.sleeper_mass_per_length_kg_m;
    rail_mass = p.rail_mass_per_length_kg_m;
    inv_ei = 1.0 / p.rail_bending_stiffness_nm2;
    ei = p.rail_bending_stiffness_nm2;
  }
};

// alpha at n circular frequencies; ok[i] = 0 where the polar form must redo the line.
__attribute__((target_clones("avx2", "default"))) void receptanceKernel(
    const TrackConstants& c, const double* __restrict omega, std::size_t n, double* __restrict re,
    double* __restrict im, double* __restrict ok) {
  for (std::size_t i = 0; i < n; ++i) {
    const double w = omega[i], w2 = w * w;
    const double pad_im = c.pad_c * w + c.pad_eta_s, ballast_im = c.ballast_c * w + c.ballast_eta_s;
    // s_f = s_p (s_b - m_s w^2) / (s_p + s_b - m_s w^2)
    const double low_re = c.ballast_re - c.sleeper_mass * w2;
    const double den_re = c.pad_re + low_re, den_im = pad_im + ballast_im;
    const double num_re = c.pad_re * low_re - pad_im * ballast_im, num_im = c.pad_re * ballast_im + pad_im * low_re;
    const double den2 = den_re * den_re + den_im * den_im;
    const double inv_den2 = 1.0 / den2;
    const double sf_re = (num_re * den_re + num_im * den_im) * inv_den2;
    const double sf_im = (num_im * den_re - num_re * den_im) * inv_den2;
    // k^4 = (m_r w^2 - s_f) / EI = x + i y
    const double x = (c.rail_mass * w2 - sf_re) * c.inv_ei, y = -sf_im * c.inv_ei;
    const double k4_2 = x * x + y * y;
    const double r1 = std::sqrt(k4_2);  // |k^4|
    // Root s of k^4 with Im s <= 0, from the principal root's magnitudes (t >= the other part).
    const double t = std::sqrt(0.5 * (r1 + std::fabs(x)));
    const double u = 0.5 * std::fabs(y) / t;
    const double s_mag_re = x >= 0.0 ? t : u;
    const double s_re = y > 0.0 ? -s_mag_re : s_mag_re;
    const double s_im = -(x >= 0.0 ? u : t);
    // k = principal root of s (Im s <= 0, so Im k <= 0 and Re k >= 0); |s| = sqrt|k^4|.
    const double t2 = std::sqrt(0.5 * (std::sqrt(r1) + std::fabs(s_re)));
    const double u2 = 0.5 * std::fabs(s_im) / t2;
    const double k_re = s_re >= 0.0 ? t2 : u2, k_im = -(s_re >= 0.0 ? u2 : t2);
    // -(1 + i) k conj(k^4) / (4 EI |k^4|^2)
    const double p_re = k_re * x + k_im * y, p_im = k_im * x - k_re * y;
    const double scale = 1.0 / (4.0 * c.ei * k4_2);
    re[i] = -(p_re - p_im) * scale;
    // A passive track (Im s_f >= 0, which validation guarantees) has Im alpha <= 0 exactly; where
    // it is 0 (undamped, below cut-on) the two roots leave a round-off of either sign: clamp it.
    const double alpha_im = -(p_re + p_im) * scale;
    im[i] = alpha_im < 0.0 ? alpha_im : 0.0;
    const double lo = den2 < k4_2 ? den2 : k4_2, hi = den2 < k4_2 ? k4_2 : den2;
    ok[i] = lo > kMinSquaredNorm && hi < kMaxSquaredNorm ? 1.0 : 0.0;
  }
}

// Lines per kernel call: the work arrays stay on the stack (and in L1).
constexpr std::size_t kBlock = 256;

void receptanceLines(const TrackParameters& p, const double* omega, std::size_t n, Complex* out) {
  const TrackConstants c(p);
  double re[kBlock], im[kBlock], ok[kBlock];
  for (std::size_t i0 = 0; i0 < n; i0 += kBlock) {
    const std::size_t len = std::min(kBlock, n - i0);
    receptanceKernel(c, omega + i0, len, re, im, ok);
    for (std::size_t k = 0; k < len; ++k)
      out[i0 + k] = ok[k] != 0.0 && std::isfinite(re[k]) && std::isfinite(im[k])
                        ? Complex(re[k], im[k])
                        : receptanceByPolarForm(p, omega[i0 + k]);
  }
}

Complex receptanceUnchecked(const TrackParameters& p, double omega) {
  Complex a;
  receptanceLines(p, &omega, 1, &a);
  return a;
}

}  // namespace

Complex foundationStiffness(const TrackParameters& p, double omega_rad_s) {
  p.validate();
  requireNonNegative("omega", omega_rad_s);
  return foundationUnchecked(p, omega_rad_s);
}

Complex railReceptance(const TrackParameters& p, double omega_rad_s) {
  p.validate();
  requireNonNegative("omega", omega_rad_s);
  return receptanceUnchecked(p, omega_rad_s);
}

std::vector<Complex> railReceptance(const TrackParameters& p, const FrequencyGrid& grid) {
  p.validate();  // once per grid; the grid's points are validated by FrequencyGrid
  std::vector<double> omega(grid.size());
  for (std::size_t i = 0; i < omega.size(); ++i) omega[i] = 2.0 * pi * grid[i];
  std::vector<Complex> out(grid.size());
  receptanceLines(p, omega.data(), omega.size(), out.data());
  return out;
}

RailReceptanceFunction::RailReceptanceFunction(const TrackParameters& p) : p_(p) { p_.validate(); }

Complex RailReceptanceFunction::operator()(double omega_rad_s) const {
  requireNonNegative("omega", omega_rad_s);
  return receptanceUnchecked(p_, omega_rad_s);
}

void RailReceptanceFunction::operator()(const double* omega, std::size_t n, Complex* out) const {
  for (std::size_t i = 0; i < n; ++i)
    if (!(omega[i] >= 0.0)) requireNonNegative("omega", omega[i]);  // the message only on failure
  receptanceLines(p_, omega, n, out);
}

TrackFrequencies characteristicFrequencies(const TrackParameters& p) {
  p.validate();
  const double mr = p.rail_mass_per_length_kg_m, ms = p.sleeper_mass_per_length_kg_m;
  const double sp = p.pad_stiffness_n_m2, sb = p.ballast_stiffness_n_m2;
  TrackFrequencies f;
  const double to_hz = 1.0 / (2.0 * pi);
  f.rail_on_pad_hz = std::sqrt(sp / mr) * to_hz;
  f.sleeper_on_ballast_hz = std::sqrt(sb / (mr + ms)) * to_hz;
  f.sleeper_antiresonance_hz = std::sqrt((sp + sb) / ms) * to_hz;
  // m_r x = s_p (s_b - m_s x)/(s_p + s_b - m_s x), x = omega^2, i.e. the two-mass system
  // m_r m_s x^2 - (m_r (s_p + s_b) + m_s s_p) x + s_p s_b = 0 (discriminant > 0 always).
  const double a = mr * ms, b = mr * (sp + sb) + ms * sp, c = sp * sb;
  const double disc = std::sqrt(b * b - 4.0 * a * c);
  const double x_hi = (b + disc) / (2.0 * a);
  const double x_lo = c / (a * x_hi);  // Vieta: no cancellation
  f.lower_cut_on_hz = std::sqrt(x_lo) * to_hz;
  f.upper_cut_on_hz = std::sqrt(x_hi) * to_hz;
  return f;
}

double findReceptanceExtremum(const TrackParameters& p, double f_lo_hz, double f_hi_hz, bool find_max,
                              int scan_points, double tol_hz) {
  p.validate();
  return locateExtremum([&](double f) { return std::abs(receptanceUnchecked(p, 2.0 * pi * f)); }, f_lo_hz, f_hi_hz,
                        find_max, scan_points, tol_hz);
}

}  // namespace wheelset
