#pragma once
// Forced response of the drive to the vertical contact forces (MODEL.md §5, analysis 5): the
// wheel loads Q_j(t) of §4 enter the creep forces (parametric excitation). Two routes:
//  - time domain: the nonlinear model integrated by fixed-step RK4 (fixed so that the result is
//    a smooth function of the design variables), wheel loads synthesised on the RK4 stage times;
//    RMS and amplitude spectra of the outputs after the transient;
//  - frequency domain: the model linearised about the stationary regime, output lines
//    Z(f_n) = sum_j H_j(f_n) dQ_j(f_n) with the same load lines and phases,
//    RMS^2 = 1/2 sum_n |Z(f_n)|^2. Fast enough for an optimiser's inner loop; it agrees with the
//    time domain for small excitation.
// Outputs: traction force variation (the force in the guidance), motor torque at the wheelset,
// friction forces on wheel 1 and wheel 2, and the torque the coupling transmits at the wheelset.
//
// Converter torque harmonics (MODEL.md §5b, opt-in): with the motor on its fixed supply f1 (the
// stationary regime's supply), the motor torque pulsates,
//   C(t) = C_m(Omega) [1 + a6 cos(2 pi 6 f1 t) + a12 cos(2 pi 12 f1 t)]   (phases 0 at t = 0),
// in the rotor's equation and in the motor-torque output (the electromagnetic torque carries it).
// Time domain: that factor on the RK4 stage times (t = 0 the start of the transient). Linearised:
// two more lines z_k = H_t(k f1) a_k C̄ (torque_response.hpp; C̄ the regime's shaft torque) added
// to each output's RMS as separate lines, RMS^2 = RMS_loads^2 + 1/2 sum_k |z_k|^2: incoherent with
// the rough-rail lines, whose frequencies differ (where k f1 falls on a load line n df exactly,
// the cross term's expected value over that line's random phase is zero, and it is left out).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/drive/drive_linear.hpp"
#include "wheelset/drive/traction_control.hpp"
#include "wheelset/numerics/signal_analysis.hpp"
#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset {

struct ForcedResponseOptions {
  // RK4 step, chosen by accuracy (test_forced_step): on the reference case every output's RMS
  // is within 2e-7 of a step 8 times finer (5e-5 s, the former default, gives the same RMS to
  // 1e-9). <= kMaxTimeStep_s; loads at 2 / step; rounded down to a whole number of steps per
  // load period 1/df.
  double time_step_s = 2.5e-4;
  double transient_s = 4.0;   // discarded, rounded up to whole periods 1/df of the load lines
  double record_s = 10.0;     // analysed, rounded up to whole periods 1/df
  double load_scale = 1.0;    // multiplies the load variations (small-excitation checks), >= 0
  /// The outputs' amplitude spectra (the forced analysis's tables): an RMS needs none, and a long
  /// record's five FFTs cost as much as its integration.
  bool spectra = true;
  /// The converter's torque harmonics on the motor's fixed supply (none: the motor's
  /// characteristic alone, every result as without this option) and that supply's frequency f1
  /// (Hz, > 0 when harmonics are given; fixedSupplyFrequency below).
  std::optional<TorqueHarmonics> harmonics;
  double supply_frequency_hz = 0;
  /// 4 steps per period of a 1000 Hz load line (the highest by default; the outputs, sampled
  /// at every step, then resolve it below their Nyquist frequency) and about 9 per period of
  /// the second torsion mode (423 Hz), well inside RK4's stability limit (|lambda h| < 2.8).
  static constexpr double kMaxTimeStep_s = 2.5e-4;
  void validate() const;
};

/// The time-domain run's size, as forcedResponse lays it out for load lines spaced df: the step
/// rounded down to whole steps per load period 1/df, the transient and the record rounded up to
/// whole periods. Known before any work (the work budget, case/work_estimate.hpp).
struct ForcedResponseSize {
  double step_s = 0, transient_s = 0, record_s = 0;
  long steps = 0;              // transient + record
  long recorded_steps = 0;     // the record's samples per output
  std::size_t load_samples = 0;  // one load period on the RK4 stage grid (2 per step)
};
ForcedResponseSize forcedResponseSize(const ForcedResponseOptions& o, double line_spacing_hz);

struct DriveChannel {
  std::string name, unit;
  double mean = 0;          // over the record
  double rms = 0;           // RMS of the variation about the mean
  AmplitudeSpectrum spectrum;  // empty unless ForcedResponseOptions::spectra
  std::vector<double> series;  // the record, sampled at every RK4 step
};

struct ForcedResponse {
  std::string method;
  double sample_rate_hz = 0, transient_s = 0, record_s = 0;
  std::array<DriveChannel, kDriveOutputs> channels;  // traction, motor torque, friction 1 and 2, coupling torque
  /// Wheel loads over the record, per wheel: where Q <= 0 the wheel has lost contact and its
  /// creep force is zero (the loads come from the linear vertical model, which does not know
  /// it: a non-zero fraction means the excitation is beyond the models' permanent contact).
  std::array<ContactLoss, 2> contact_loss;
};
ForcedResponse forcedResponse(const DriveModel& m, const StationaryRegime& r, const VerticalSpectra& loads,
                              const ForcedResponseOptions& o = {});

/// One harmonic order's line in the linearised response: z = H_t(k f1) a_k C̄ per output.
struct TorqueHarmonicLine {
  int order = 6;                    // k
  double frequency_hz = 0;          // k f1
  double torque_amplitude_nm = 0;   // a_k C̄ at the motor shaft
  std::array<Complex, kDriveOutputs> response{};  // the outputs' complex amplitudes (cos phase 0 at t = 0)
};

struct LinearForcedResponse {
  std::string method;
  std::vector<double> frequency_hz;                       // empty without lines
  std::array<std::vector<Complex>, kDriveOutputs> lines;  // empty without lines (the load lines only)
  std::array<double, kDriveOutputs> rms{};                // all lines: the loads' and the harmonics'
  std::array<double, kDriveOutputs> loads_rms{};          // the load lines' alone (= rms without harmonics)
  std::vector<TorqueHarmonicLine> harmonics;              // empty without harmonics
  /// The stability margin of the regime linearised about: the largest real part of the
  /// linearised drive's eigenvalues, 1/s (DriveFrequencyResponse::maxRealPart). > 0: the regime
  /// is unstable, a disturbance grows, and these lines and RMS describe no steady state.
  double regime_max_real_part = 0;
};
/// keep_lines false: the RMS only (what an objective needs), no line spectra kept.
LinearForcedResponse linearForcedResponse(const DriveModel& m, const StationaryRegime& r, const VerticalSpectra& loads,
                                          double load_scale = 1.0, bool keep_lines = true);
/// The same with a precomputed frequency response (the optimiser's inner loop).
LinearForcedResponse linearForcedResponse(const DriveFrequencyResponse& h, const VerticalSpectra& loads,
                                          double load_scale = 1.0, bool keep_lines = true);

/// The supply frequency f1 (Hz) of a drive model's fixed supply: the equivalent circuit's, or
/// p Omega_sync / 2 pi of the Kloss motor (p pole pairs, motor.pole_pairs).
double fixedSupplyFrequency(const DriveModel& m, int pole_pairs);
/// The harmonic orders' lines (6 f1, 12 f1; an order of amplitude 0 too) at a regime on the
/// fixed supply f1.
std::vector<TorqueHarmonicLine> torqueHarmonicLines(const DriveModel& m, const StationaryRegime& r,
                                                    const TorqueHarmonics& h, double supply_frequency_hz);
/// Adds harmonic lines to a linearised response: each output's rms becomes
/// sqrt(rms^2 + 1/2 sum_k |z_k|^2), loads_rms keeps the loads' part, `harmonics` lists the lines.
void addTorqueHarmonics(LinearForcedResponse& r, std::vector<TorqueHarmonicLine> lines);

}  // namespace wheelset
