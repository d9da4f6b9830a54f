#pragma once
// Start-up of the locomotive at the adhesion limit (MODEL.md §5b): the drive of §5 on the
// converter (supply_motor.hpp) under traction control (traction_control.hpp), coupled to the
// train's longitudinal motion, driven by the rough rails' contact forces, integrated by RK4 with a
// fixed step from a starting speed to a target speed.
//
// Frame: absolute speeds (the frame of §5's fixed-speed model moves with the train here). State:
//   u, w_m        twist of shaft + coupling (rad), rotor speed (rad/s)
//   q1, q2        elastic torsion modal coordinates; v0, v1, v2 modal velocities (v0 the rigid
//                 rotation's, absolute: theta' = sum_n Phi_n(x) v_n)
//   x, x'         rebound of the wheelset ahead of the bogie frame (m, m/s)
//   V, X          train speed (m/s) and distance (m)
//   theta_e       the supply's phase angle (rad), theta_e' = 2 pi f1: the harmonics' phase
//   w_f           the rotor-speed measurement, first-order filtered (tau_f)
//   k             the anti-slip control's torque factor in [k_min, 1]
//   E_*           energy integrals (J): motor work, contact slip loss, damping, running resistance,
//                 gradient; their balance with the mechanical energy checks the integration
// Equations (per driven wheelset; the train is n_d equal shares, each with one driven wheelset):
//   T = 2 k_y x + 2 c_y x'                                   guidance force on the frame
//   m_t V' = T - (A + B V + C V^2) / n_d - m_t g sin(gamma),  m_t = (m_loco + m_trailing)/n_d - m_w
//   m_w (V' + x'') = F_1 + F_2 - T - m_w g sin(gamma)
//   s_j = (R theta'(x_j) - (V + x')) / V,  F_j = F_Polach(s_j, V, Q_j(t))
//   J_m w_m' = C(w_m; f1, U1) [1 + a6 cos 6 theta_e + a12 cos 12 theta_e] - T_a
//   v_n' = Phi_n(b) i T_a - R sum_j Phi_n(x_j) F_j - 2 zeta_n omega_n v_n - omega_n^2 q_n
//   f1 = p w_f / 2 pi + f2(C_cmd / i, f1) (slip-frequency controller), U1 by the V/f law,
//   C_cmd = C_d(V) ramp(t) k (wheelset torque: traction characteristic, start ramp, anti-slip)
//   anti-slip: measured creepage s_m = (w_f R / i - V) / V and its rate; while s_m or its rate
//   passes its threshold k falls at the reduction rate, else it recovers at the recovery rate.
// Loads: Q_j(t) = Q0 + dQ_j(t), synthesised per record of one load period 1/df (4 s at df 0.25
// Hz) from the rough rails' contact-force lines at the speed the train has when the record
// starts (quasi-stationary excitation: the speed changes by a few per cent within a record).

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "wheelset/drive/traction_control.hpp"
#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset {

struct TrainParameters {
  double locomotive_mass_kg = 120000;
  double trailing_mass_kg = 600000;
  static constexpr int kMaxDrivenWheelsets = 64;  // a long multiple unit
  int driven_wheelsets = 6;
  double resistance_a_n = 8000;          // A, whole train
  double resistance_b_ns_m = 200;        // B
  double resistance_c_ns2_m2 = 6;        // C
  double gradient = 0;                   // rise over run, > 0 uphill

  void validate() const;
  static TrainParameters fromTable(const ParameterTable& t);
  /// Mass per driven wheelset (locomotive + train) / n_d, kg.
  double equivalentMass() const { return (locomotive_mass_kg + trailing_mass_kg) / driven_wheelsets; }
  /// Running resistance of the whole train at speed V (N).
  double resistance(double speed_m_s) const {
    return resistance_a_n + resistance_b_ns_m * speed_m_s + resistance_c_ns2_m2 * speed_m_s * speed_m_s;
  }
};

struct StartUpOptions {
  double start_speed_m_s = 5.0 / 3.6;   // >= the drive's lowest running speed
  double target_speed_m_s = 70.0 / 3.6; // > start
  double max_duration_s = 300;          // the run stops here if the target is not reached
  double time_step_s = 2.5e-4;          // RK4, fixed (<= 2.5e-4: 4 steps per period of 1 kHz)
  double output_rate_hz = 250;          // recorded samples per second (rounded to whole steps): >= 4 per period of the 55 Hz torsion mode
  bool rough_rails = true;              // loads from the rough rails (else Q = Q0)
  bool anti_slip = true;
  bool harmonics = true;                // the converter's torque harmonics
  /// Mean creepage beyond which the wheels spin (macro-slip): the run stops with that event.
  double wheel_spin_creepage = 0.5;
  /// Traction-force oscillation amplitude (N) above which, on the descending branch, a window
  /// counts towards a stick-slip burst; <= 0: a tenth of the nominal tractive force C_n / R
  /// (rough rails alone give a few per cent: 1.3–1.4 kN RMS in the thesis).
  double burst_amplitude_n = 0;
  static constexpr double kMaxDuration_s = 3600;
  void validate() const;
};

/// The contact-force lines (VerticalSpectra with the contact force filled) at a running speed.
using LoadLinesAtSpeed = std::function<VerticalSpectra(double speed_m_s)>;

/// The recorded histories, at output_rate_hz.
struct StartUpHistory {
  std::vector<double> time_s, speed_m_s, distance_m, supply_frequency_hz, demand_wheelset_torque_nm, torque_factor,
      creepage1, creepage2, measured_creepage, adhesion_creepage, traction_force_n, motor_torque_wheelset_nm,
      coupling_torque_wheelset_nm, friction1_n, friction2_n;
};

struct StartUpEvent {
  double time_s = 0;
  double speed_m_s = 0;
  std::string kind;    // descending-branch, ascending-branch, stick-slip, anti-slip, anti-slip-end,
                       // target-reached, wheel-spin, duration-limit
  double duration_s = 0;       // stick-slip and anti-slip: how long
  double frequency_hz = 0;     // stick-slip: the oscillation's frequency
  double amplitude_n = 0;      // stick-slip: the traction force's amplitude
};

/// The named outputs of a start-up (peak and RMS values, counts).
struct StartUpOutputs {
  bool target_reached = false;
  bool wheel_spin = false;
  double duration_s = 0;                    // simulated
  double time_to_target_s = 0;              // NaN when not reached
  double distance_m = 0;
  double final_speed_m_s = 0;
  double mean_acceleration_m_s2 = 0;
  double traction_force_peak_n = 0;
  double traction_force_variation_rms_n = 0;  // about its 0.5 s moving mean
  double coupling_torque_peak_nm = 0;         // max |i T_a|
  double coupling_torque_variation_rms_nm = 0;
  double creepage_peak = 0;                   // of the two wheels' mean
  double descending_branch_time_s = 0;
  int stick_slip_bursts = 0;
  double stick_slip_peak_amplitude_n = 0;
  int anti_slip_interventions = 0;
  double anti_slip_time_s = 0;
  double min_torque_factor = 1;
  double energy_balance_residual = 0;         // |motor work - all sinks - mech. energy gain| / motor work
};

struct StartUpResult {
  StartUpHistory history;
  std::vector<StartUpEvent> events;
  StartUpOutputs outputs;
  std::string method;
};

/// The start-up; cancellable between steps (numerics/cancellation.hpp). `loads` is called once per
/// load record when rough_rails is set.
StartUpResult startUp(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                      const ControlParameters& control, const TorqueHarmonics& harmonics, const TrainParameters& train,
                      const LoadLinesAtSpeed& loads, const StartUpOptions& options);

}  // namespace wheelset
