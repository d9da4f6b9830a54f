#pragma once
// Vertical wheelset – bogie – track interaction in the frequency domain (MODEL.md §4), moving-
// irregularity model: the wheels stand still and the roughness r_j passes under them. With the
// linearised Hertz spring k_H at each contact, the vehicle receptance A_w at the wheels and the
// rail point receptance alpha_r (rails uncoupled), the contact-force variations satisfy
//   (I / k_H + A_w(omega) + alpha_r(omega) I) dQ(omega) = r(omega).
// Sign conventions: displacements positive downward; r positive where the rail surface is
// high (it compresses the contact); dQ positive in compression. The wheel then moves
// z_w = -A_w dQ, the rail z_r = alpha_r dQ, and dQ / k_H = z_w - z_r + r.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "wheelset/numerics/frequency_grid.hpp"
#include "wheelset/contact/hertz_contact.hpp"
#include "wheelset/vertical/roughness.hpp"
#include "wheelset/numerics/time_synthesis.hpp"
#include "wheelset/vertical/track.hpp"
#include "wheelset/vertical/vertical_vehicle.hpp"

namespace wheelset {

/// Scratch of the vertical model's many-line calls (frf over lines, responseSpectra): per line
/// the circular frequency, the rail receptance and the vehicle's wheel receptance. It holds no
/// result and any content is overwritten; a caller evaluating many cases (CaseEvaluator) keeps
/// one so that the buffers are allocated once. Not shared between threads.
struct VerticalWorkspace {
  std::vector<double> omega_rad_s;
  std::vector<Complex> rail_receptance;
  std::vector<Eigen::Matrix2cd> wheel_receptance;
};

struct VerticalOptions {
  int elastic_modes = 2;  // elastic wheelset modes in the modal vehicle model (>= 0)
  bool damped = true;     // false: no track, suspension or modal damping (undamped FRFs)
};

/// Outputs of the vertical model, each a 2-vector over the wheels (wheel 1, wheel 2).
enum class VerticalOutput {
  kContactForce,         // dQ, N
  kRailDisplacement,     // rail at the contact, m (down)
  kWheelDisplacement,    // wheel at the contact, m (down)
  kBogieAboveWheels,     // suspended mass above the wheel, m (down)
  kAxleBoxAcceleration,  // axle box on the wheel's side, m/s^2 (down)
};
inline constexpr std::array<VerticalOutput, 5> kVerticalOutputs = {
    VerticalOutput::kContactForce, VerticalOutput::kRailDisplacement, VerticalOutput::kWheelDisplacement,
    VerticalOutput::kBogieAboveWheels, VerticalOutput::kAxleBoxAcceleration};
std::string_view toString(VerticalOutput o);  // e.g. "contact_force"
std::string_view unitOf(VerticalOutput o);    // SI unit of the output, e.g. "N"

/// Transfer matrices at one frequency: output_j per unit roughness r_k (columns k = rail 1, 2).
struct VerticalFrfPoint {
  std::array<Eigen::Matrix2cd, 5> by_output;  // indexed by VerticalOutput
  const Eigen::Matrix2cd& operator[](VerticalOutput o) const { return by_output[static_cast<int>(o)]; }
};

class VerticalInteraction {
 public:
  /// Validates every input. The contact stiffness is the Hertz k_H at the static wheel load Q0
  /// for the wheelset's wear state (rolling radius).
  VerticalInteraction(const WheelsetParameters& w, const SuspensionParameters& s, const ContactParameters& c,
                      const TrackParameters& t, VerticalOptions o = {});
  /// The reference set with one of the pad presets (hysteretic track damping).
  static VerticalInteraction reference(PadPreset pads, VerticalOptions o = {});

  VerticalFrfPoint frf(double omega_rad_s) const;
  std::vector<VerticalFrfPoint> frf(const FrequencyGrid& grid) const;
  /// The same for a rail receptance computed beforehand (railReceptance below), omega > 0.
  VerticalFrfPoint frf(double omega_rad_s, Complex rail_receptance) const;
  /// At n lines at once (omega > 0, with their rail receptances): the values of the call above.
  std::vector<VerticalFrfPoint> frf(const double* omega_rad_s, const Complex* rail_receptance, std::size_t n) const;
  /// The same with the caller's scratch (only its wheel_receptance is used: omega_rad_s and
  /// rail_receptance may point into the workspace).
  std::vector<VerticalFrfPoint> frf(const double* omega_rad_s, const Complex* rail_receptance, std::size_t n,
                                    VerticalWorkspace& ws) const;
  /// The rail receptance at n circular frequencies (>= 0), in vectorised blocks: the values of
  /// the line-by-line call.
  void railReceptance(const double* omega_rad_s, std::size_t n, Complex* out) const;

  const HertzContact& contact() const { return contact_; }
  const TrackParameters& track() const { return track_; }
  const VerticalVehicle& vehicle() const { return vehicle_; }
  double staticWheelLoad() const { return contact_params_.static_wheel_load_n; }
  /// How the result was computed: track damping model, damped or not, number of modes.
  std::string description() const;

 private:
  ContactParameters contact_params_;
  TrackParameters track_;
  RailReceptanceFunction rail_;  // track_ validated once, evaluated per line
  VerticalOptions options_;
  VerticalVehicle vehicle_;
  HertzContact contact_;
  VerticalFrfPoint frfWith(double omega, Complex alpha, const VehicleReceptance& v) const;
};

/// Response lines for a roughness line spectrum with its rail phases: for each output and wheel
/// the complex line amplitude X_jn = sum_k H_jk(f_n) a_n e^{i phi_kn}, so that
/// x_j(t) = sum_n |X_jn| cos(2 pi f_n t + arg X_jn).
struct VerticalSpectra {
  std::string description;
  std::vector<double> frequency_hz;
  std::array<std::array<std::vector<Complex>, 2>, 5> lines;  // [output][wheel][line]
  const std::vector<Complex>& at(VerticalOutput o, int wheel) const { return lines[static_cast<int>(o)][wheel]; }
  /// RMS of the output over the lines, sqrt(sum |X|^2 / 2), in the output's unit.
  double rms(VerticalOutput o, int wheel) const;
};
VerticalSpectra responseSpectra(const VerticalInteraction& model, const RoughnessLines& roughness,
                                const RailPhases& phases);

/// The complex roughness line amplitudes a_n e^{i phi_kn} of rail k = 1, 2.
struct RoughnessPhasors {
  std::vector<double> frequency_hz;
  std::vector<Complex> rail1, rail2;
  std::string provenance;
};
RoughnessPhasors roughnessPhasors(const RoughnessLines& roughness, const RailPhases& phases);
/// The response lines for phasors; contact_only: the contact force alone (the other outputs
/// left empty), the same values as with every output.
VerticalSpectra responseSpectra(const VerticalInteraction& model, const RoughnessPhasors& roughness,
                                bool contact_only = false);
/// The same with the caller's scratch (the same values): for a loop over many cases.
VerticalSpectra responseSpectra(const VerticalInteraction& model, const RoughnessPhasors& roughness, bool contact_only,
                                VerticalWorkspace& ws);

/// Q_j(t) = Q0 + sum_n |dQ_jn| cos(2 pi f_n t + arg dQ_jn), sampled on `grid`.
/// Loss of wheel-rail contact in a wheel-load series. The vertical model is linear and assumes
/// permanent contact (the Hertz spring also pulls): Q <= 0 marks where that assumption fails.
struct ContactLoss {
  double min_load_n = 0;  // smallest Q in the series
  double fraction = 0;    // fraction of the samples with Q <= 0
};
ContactLoss contactLoss(const std::vector<double>& load_n);
/// Expected fraction of time with Q <= 0 for a Gaussian load of mean Q0 and RMS variation
/// sigma (many lines of random phase): 0.5 erfc(Q0 / (sigma sqrt 2)).
double gaussianContactLossFraction(double static_load_n, double rms_variation_n);

struct ContactForceSeries {
  TimeGrid grid;
  std::vector<double> wheel1_n, wheel2_n;
  std::array<ContactLoss, 2> loss;  // per wheel
};
ContactForceSeries contactForceSeries(const VerticalSpectra& spectra, double static_load_n, const TimeGrid& grid);

}  // namespace wheelset
