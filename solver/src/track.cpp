#include "wheelset/track.hpp"

#include "wheelset/extremum.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "wheelset/validation.hpp"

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
  if (damping == TrackDamping::kViscous) {
    const double f_match =
        viscous_match_hz ? *viscous_match_hz : characteristicFrequencies(p).sleeper_antiresonance_hz;
    p = p.withViscousMatchedAt(f_match);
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

Complex receptanceUnchecked(const TrackParameters& p, double omega) {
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
  p.validate();
  std::vector<Complex> out;
  out.reserve(grid.size());
  for (double f : grid.hz()) out.push_back(receptanceUnchecked(p, 2.0 * pi * f));
  return out;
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
