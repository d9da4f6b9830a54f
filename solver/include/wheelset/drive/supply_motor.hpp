#pragma once
// The traction motor on a static frequency converter (MODEL.md §5b): the equivalent circuit at
// any supply frequency f1 and phase voltage U1, the V/f law that sets U1 from f1, and the
// slip-frequency inverse a traction controller uses.
//
// Circuit per phase (magnetising branch neglected, as in motor.hpp): stator resistance R1,
// rotor resistance R2' (referred to the stator), leakage inductance L = (X1 + X2') / omega1 —
// the reactance X = omega1 L scales with f1. Torque at the motor shaft, slip s = 1 - p Omega / omega1:
//   C = (3 p / omega1) U1^2 (R2/s) / ((R1 + R2/s)^2 + X^2).
// Breakdown (dC/ds = 0): s_k = R2 / sqrt(R1^2 + X^2), C_k = 3 p U1^2 / (2 omega1 (R1 + sqrt(R1^2 + X^2))).
// With R1 = 0 and the flux psi = U1 / omega1: C = 3 p psi^2 R2 omega2 / (R2^2 + L^2 omega2^2), a
// function of the slip angular frequency omega2 = s omega1 alone, so with U1/f1 constant C_k and
// s_k f1 = R2 / (2 pi L) do not depend on f1 (the Kloss curve shifts along the speed axis).
//
// Calibration (consistent with today's nominal point): at the nominal supply f_n = p Omega_sync / 2 pi
// (Omega_sync of the Kloss motor), U_n = U(f_n) by the V/f law, the R1 = 0 circuit is the Kloss
// characteristic (EquivalentCircuitMotor::matchingKloss): L = 3 p U_n^2 / (2 omega_n^2 C_k),
// R2 = s_k omega_n L; R1 = stator_resistance_ratio x omega_n L. At the nominal supply the motor is
// therefore today's motor exactly (Kloss for R1 = 0, the case's circuit for R1 > 0).
//
// V/f law: U1 = U_b [b + (1 - b) f1 / f_b] below the base frequency f_b (b: the low-frequency
// voltage boost, a fraction of U_b, that makes up for the stator resistance's drop), U1 = U_b above
// (field weakening: C_k ~ 1 / f1^2).

#include <cmath>
#include <numbers>

#include "wheelset/drive/motor.hpp"
#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

struct SupplyParameters {
  static constexpr int kMaxPolePairs = 12;  // beyond any traction motor (24 poles)
  int pole_pairs = 2;                   // p in [1, kMaxPolePairs]
  double base_frequency_hz = 56.23;     // f_b > 0, end of the constant-flux range
  double base_phase_voltage_v = 1000;   // U_b > 0 (scales the circuit's impedances only)
  double voltage_boost = 0.0;           // b = U(0) / U_b in [0, 1)
  double stator_resistance_ratio = 0.0; // R1 / X at the nominal supply, >= 0

  void validate() const;
  /// Reads motor.pole_pairs, motor.base_frequency, motor.base_phase_voltage, motor.voltage_boost;
  /// R1 / X is the case's (AnalysisCase::stator_resistance_ratio).
  static SupplyParameters fromTable(const ParameterTable& t, double stator_resistance_ratio);
};

class SupplyMotor {
 public:
  SupplyMotor(const KlossMotor& kloss, const SupplyParameters& s);

  const SupplyParameters& supply() const { return s_; }
  int polePairs() const { return s_.pole_pairs; }
  double nominalSupplyFrequency() const { return f_nominal_; }  // f_n, Hz
  double statorResistance() const { return r1_; }               // ohm
  double rotorResistance() const { return r2_; }                // ohm (referred to the stator)
  double leakageInductance() const { return l_; }               // H (X1 + X2') / omega1
  /// Phase voltage of the V/f law at supply frequency f1 > 0 (V).
  double voltage(double f1_hz) const;
  /// The circuit at (f1, U1): motor.hpp's type, whose torque() the drive model evaluates.
  EquivalentCircuitMotor atSupply(double f1_hz, double u1_v) const;
  EquivalentCircuitMotor atFrequency(double f1_hz) const { return atSupply(f1_hz, voltage(f1_hz)); }

  /// Torque at the motor shaft (N m) at rotor speed Omega (rad/s) on supply (f1, U1): the circuit
  /// formula, written with R2 s in the numerator so that s = 0 is regular.
  template <class T>
  T torque(const T& rotor_speed, double f1_hz, double u1_v) const {
    const double omega1 = 2.0 * std::numbers::pi * f1_hz;
    const T s = 1.0 - s_.pole_pairs * rotor_speed / omega1;
    const T r1s = r1_ * s + r2_;
    const double x = omega1 * l_;
    return 3.0 * s_.pole_pairs * u1_v * u1_v * r2_ * s / (omega1 * (r1s * r1s + x * x * s * s));
  }

  struct Breakdown {
    double torque_nm = 0;           // C_k at the motor shaft (motoring)
    double slip = 0;                // s_k
    double slip_frequency_hz = 0;   // s_k f1
    double rotor_speed_rad_s = 0;   // (1 - s_k) omega1 / p
  };
  /// The motoring breakdown point at (f1, U1), closed form.
  Breakdown breakdown(double f1_hz, double u1_v) const;

  /// The slip-frequency controller's model of the motor: the R1 = 0 circuit at the flux the V/f
  /// law aims at, psi = U_b / (2 pi f_b) up to the base frequency (the boost restores it against
  /// R1) and U_b / (2 pi f1) above (field weakening). The slip frequency f2 (Hz) at which that
  /// model develops the shaft torque C at supply f1, on the stable branch and bounded by its
  /// breakdown (|C| >= C_k: f2 = +-s_k f1, the breakdown slip frequency); C < 0 brakes (f2 < 0).
  double slipFrequencyFor(double torque_nm, double f1_hz) const;
  /// The controller's model's breakdown torque at f1 (N m at the shaft): 3 p psi^2 / (2 L).
  double controllerBreakdownTorque(double f1_hz) const;
  /// The supply the slip-frequency controller sets for shaft torque C at rotor speed Omega:
  /// f1 = p Omega / 2 pi + f2(C, f1) (a fixed point in f1 through the flux, solved to 1e-12 Hz).
  double controlledFrequency(double torque_nm, double rotor_speed_rad_s) const;
  /// The largest slip frequency the controller sets: the breakdown's, R2 / (2 pi L) (Hz).
  double slipFrequencyBound() const;

 private:
  SupplyParameters s_;
  double f_nominal_ = 0, r1_ = 0, r2_ = 0, l_ = 0;
  double slip_bound_hz_ = 0;  // R2 / (2 pi L), the breakdown slip frequency
  double ck_base_ = 0;        // the controller model's breakdown torque up to the base frequency
  double breakdownUnchecked(double f1_hz) const;
  double slipUnchecked(double torque_nm, double ck) const;
};

}  // namespace wheelset
