#pragma once
// Traction control of the converter-fed drive (MODEL.md §5b): the tractive-effort demand (the
// traction characteristic), the slip-frequency controller that sets the supply from the rotor
// speed, the anti-slip control's parameters, and the controlled stationary regime at a running
// speed (what the Campbell diagram linearises about).
//
// Traction characteristic, torque at the wheelset: C_d(V) = min(r C_n, C_n V_b / V): the starting
// torque r C_n (constant torque) up to V_b / r, then the nominal power C_n V_b / R (constant
// power) through the nominal point, with C_n the nominal wheelset torque and V_b the nominal speed
// V_n (the speed limit of the traction characteristic at nominal torque). r = 1: constant torque
// up to V_n; r > 1: a starting tractive effort above the nominal one (the LE 5100's is about
// 1.4 C_n / R per wheelset, an estimate).
// Controlled regime at speed V: the creepage s_0 at which the creep forces carry C_d(V) on the
// ascending branch, the rotor at i V (1 + s_0) / R, the supply f1 the slip-frequency controller
// sets for C_d / i there, and the drive model on that fixed supply; the regime is then solved on
// the circuit itself (stationary_regime.hpp), so that a controller model that differs from the
// motor (R1 > 0) gives the torque the motor really develops.

#include <cmath>
#include <optional>

#include "wheelset/drive/stationary_regime.hpp"
#include "wheelset/drive/supply_motor.hpp"

namespace wheelset {

struct TractionCharacteristic {
  double nominal_wheelset_torque_nm = 29443.0;  // C_n > 0
  double base_speed_m_s = 19.8333333333333;     // V_b > 0
  double demand_ratio = 1.0;                    // r in (0, 2.5]: starting torque / C_n

  void validate() const;
  /// drive.nominal_wheelset_torque, drive.nominal_speed and control.start_torque_ratio.
  static TractionCharacteristic fromTable(const ParameterTable& t);
  /// C_d(V), N m at the wheelset.
  double demand(double speed_m_s) const;
};

/// The controllers' parameters (control.*), all estimates with provenance in the parameter set.
struct ControlParameters {
  double speed_filter_time_constant_s = 0.01;  // tau_f > 0 of the rotor-speed measurement
  double torque_ramp_time_s = 2.0;             // demand ramp at start, >= 0
  double anti_slip_creepage = 0.06;            // threshold on the measured creepage, > 0
  double anti_slip_creepage_rate_per_s = 0.5;  // threshold on its rate, > 0
  double anti_slip_reduction_rate_per_s = 2;   // torque factor's fall while triggered, > 0
  double anti_slip_recovery_rate_per_s = 0.2;  // its recovery afterwards, > 0
  double anti_slip_min_factor = 0.3;           // lowest torque factor, in [0, 1)

  void validate() const;
  static ControlParameters fromTable(const ParameterTable& t);
};

/// The converter's torque harmonics: C(t) = C [1 + a6 cos(6 theta_e) + a12 cos(12 theta_e)] with
/// theta_e the supply's phase angle (2 pi f1 t at a fixed supply).
struct TorqueHarmonics {
  double order6_amplitude = 0.02;   // a6 >= 0, fraction of the mean torque
  double order12_amplitude = 0.01;  // a12 >= 0
  void validate() const;
  static TorqueHarmonics fromTable(const ParameterTable& t);
  double factor(double supply_phase_rad) const {
    const double c6 = std::cos(6.0 * supply_phase_rad);  // cos 12x = 2 cos^2 6x - 1: one cos call
    return 1.0 + order6_amplitude * c6 + order12_amplitude * (2.0 * c6 * c6 - 1.0);
  }
};

/// The drive at speed V on the supply the controller sets for the traction characteristic.
struct ControlledRegime {
  double speed_m_s = 0;
  double demand_wheelset_torque_nm = 0;  // C_d(V)
  double supply_frequency_hz = 0;        // f1
  double supply_voltage_v = 0;           // U1 by the V/f law
  double slip_frequency_hz = 0;          // f2 = f1 - p Omega / 2 pi at the regime
  DriveModel model;                      // at V, the motor on (f1, U1)
  StationaryRegime regime;               // its ascending-branch regime
};

/// The controlled regime at speed V (>= the drive's lowest running speed). DomainError
/// (ValidationError::outsideDomain) when the demand exceeds the adhesion limit at V: no
/// ascending-branch regime carries it.
ControlledRegime controlledRegime(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                                  double speed_m_s);
/// The same for a given demanded wheelset torque (N m) at speed V.
ControlledRegime controlledRegimeAtTorque(const DriveModel& base, const SupplyMotor& motor, double wheelset_torque_nm,
                                          double speed_m_s);

/// The same drive on a fixed supply (f1, U1): the model whose stationary regimes are those of
/// stationary_regime.hpp with that circuit.
DriveModel onSupply(const DriveModel& base, const SupplyMotor& motor, double f1_hz, double u1_v);

}  // namespace wheelset
