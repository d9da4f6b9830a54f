#pragma once
// Mechanical characteristic of the three-phase asynchronous (squirrel-cage) traction motor,
// MODEL.md §5: supply voltage and frequency constant, no electromagnetic dynamics.
//
// Kloss: C = 2 C_k s s_k / (s^2 + s_k^2) (= 2 C_k / (s/s_k + s_k/s), smooth through s = 0,
// negative when generating), motor slip s = 1 - Omega / Omega_sync.
// Calibration from the reference data: at the nominal speed V_n with ideal rolling (no
// creepage) the rotor turns at i V_n / R_ref and the motor slip is s_n, so
// Omega_sync = i V_n / (R_ref (1 - s_n)); the breakdown slip follows from the nominal point on
// the stable branch, s_k = s_n (c + sqrt(c^2 - 1)), c = C_k / C_n; torques are given at the
// wheelset (C_n) and divided by the gear ratio at the motor shaft.
//
// Equivalent circuit (option): C = 3 p U^2 (R2/s) / (omega_1 [(R1 + R2/s)^2 + X^2]) with the
// magnetising branch neglected; with R1 = 0 it is exactly Kloss with s_k = R2/X and
// C_k = 3 p U^2 / (2 omega_1 X). `EquivalentCircuitMotor::matchingKloss` builds that circuit.

#include <cmath>
#include <string_view>

#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

struct MotorParameters {
  double nominal_wheelset_torque_nm = 29443.0;  // C_n at the wheelset, > 0
  double gear_ratio = 5.5;                      // i > 0 (motor speed / wheelset speed)
  double breakdown_torque_ratio = 2.5;          // C_k / C_n > 1
  double nominal_slip = 0.012;                  // s_n in (0, 1)
  double nominal_speed_m_s = 19.8333333333333;  // V_n > 0
  double reference_wheel_radius_m = 0.625;      // R_ref > 0 (new wheels: the supply is set for them)

  void validate() const;
  /// Reads the drive.* and motor.* keys; R_ref is the new-wheel radius.
  static MotorParameters fromTable(const ParameterTable& t);
};

class KlossMotor {
 public:
  explicit KlossMotor(const MotorParameters& p);
  double synchronousSpeed() const { return omega_sync_; }  // rad/s at the motor shaft
  double breakdownSlip() const { return s_k_; }
  double breakdownTorque() const { return c_k_; }          // N m at the motor shaft
  const MotorParameters& parameters() const { return p_; }

  /// Torque at the motor shaft (N m) at rotor speed Omega (rad/s).
  template <class T>
  T torque(const T& rotor_speed) const {
    const T s = 1.0 - rotor_speed / omega_sync_;
    return 2.0 * c_k_ * s_k_ * s / (s * s + s_k_ * s_k_);
  }

 private:
  MotorParameters p_;
  double omega_sync_, s_k_, c_k_;
};

/// Equivalent-circuit motor (per-phase values, SI).
struct EquivalentCircuitMotor {
  int pole_pairs = 2;
  double phase_voltage_v = 1000.0;
  double supply_frequency_hz = 50.0;
  double stator_resistance_ohm = 0.0;  // R1 >= 0
  double rotor_resistance_ohm = 0.05;  // R2' > 0, referred to the stator
  double leakage_reactance_ohm = 1.0;  // X = X1 + X2' > 0

  void validate() const;
  double synchronousSpeed() const;  // rad/s: 2 pi f / p
  /// Torque at the motor shaft (N m) at rotor speed Omega (rad/s); written with R2 s in the
  /// numerator so that s = 0 is regular.
  template <class T>
  T torque(const T& rotor_speed) const {
    const double omega1 = 2.0 * M_PI * supply_frequency_hz;
    const T s = 1.0 - rotor_speed / synchronousSpeed();
    const T r1s = stator_resistance_ohm * s + rotor_resistance_ohm;
    const double x = leakage_reactance_ohm;
    return 3.0 * pole_pairs * phase_voltage_v * phase_voltage_v * rotor_resistance_ohm * s /
           (omega1 * (r1s * r1s + x * x * s * s));
  }
  /// The R1 = 0 circuit whose characteristic is the given Kloss one (same Omega_sync, s_k, C_k),
  /// for the given pole pairs and phase voltage.
  static EquivalentCircuitMotor matchingKloss(const KlossMotor& m, int pole_pairs, double phase_voltage_v);
};

}  // namespace wheelset
