#include "wheelset/drive/supply_motor.hpp"

#include <algorithm>

#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

void SupplyParameters::validate() const {
  require(pole_pairs >= 1 && pole_pairs <= kMaxPolePairs, "motor.pole_pairs", pole_pairs,
          "1 <= motor.pole_pairs <= " + std::to_string(kMaxPolePairs));
  requirePositive("motor.base_frequency", base_frequency_hz);
  requirePositive("motor.base_phase_voltage", base_phase_voltage_v);
  requireFinite("motor.voltage_boost", voltage_boost);
  require(voltage_boost >= 0 && voltage_boost < 1, "motor.voltage_boost", voltage_boost,
          "0 <= motor.voltage_boost < 1 (a fraction of the base voltage at 0 Hz)");
  requireNonNegative("case.stator_resistance_ratio", stator_resistance_ratio);
}

SupplyParameters SupplyParameters::fromTable(const ParameterTable& t, double stator_resistance_ratio) {
  SupplyParameters s;
  s.pole_pairs = t.getCount("motor.pole_pairs", 1, kMaxPolePairs);
  s.base_frequency_hz = t.get("motor.base_frequency", "Hz");
  s.base_phase_voltage_v = t.get("motor.base_phase_voltage", "V");
  s.voltage_boost = t.get("motor.voltage_boost", "1");
  s.stator_resistance_ratio = stator_resistance_ratio;
  s.validate();
  return s;
}

SupplyMotor::SupplyMotor(const KlossMotor& kloss, const SupplyParameters& s) : s_(s) {
  s_.validate();
  f_nominal_ = kloss.synchronousSpeed() * s_.pole_pairs / (2 * pi);
  const double omega_n = 2 * pi * f_nominal_, u_n = voltage(f_nominal_);
  // matchingKloss's circuit, written with the inductance: X_n = 3 p U_n^2 / (2 omega_n C_k).
  const double x_n = 3.0 * s_.pole_pairs * u_n * u_n / (2.0 * omega_n * kloss.breakdownTorque());
  l_ = x_n / omega_n;
  r2_ = kloss.breakdownSlip() * x_n;
  r1_ = s_.stator_resistance_ratio * x_n;
  slip_bound_hz_ = r2_ / (2 * pi * l_);
  const double psi_b = s_.base_phase_voltage_v / (2 * pi * s_.base_frequency_hz);
  ck_base_ = 3.0 * s_.pole_pairs * psi_b * psi_b / (2.0 * l_);
}

double SupplyMotor::voltage(double f1_hz) const {
  requirePositive("supply_frequency", f1_hz);
  if (f1_hz >= s_.base_frequency_hz) return s_.base_phase_voltage_v;
  const double b = s_.voltage_boost;
  return s_.base_phase_voltage_v * (b + (1.0 - b) * f1_hz / s_.base_frequency_hz);
}

EquivalentCircuitMotor SupplyMotor::atSupply(double f1_hz, double u1_v) const {
  requirePositive("supply_frequency", f1_hz);
  requirePositive("supply_voltage", u1_v);
  EquivalentCircuitMotor c;
  c.pole_pairs = s_.pole_pairs;
  c.phase_voltage_v = u1_v;
  c.supply_frequency_hz = f1_hz;
  c.stator_resistance_ohm = r1_;
  c.rotor_resistance_ohm = r2_;
  c.leakage_reactance_ohm = 2 * pi * f1_hz * l_;
  c.validate();
  return c;
}

SupplyMotor::Breakdown SupplyMotor::breakdown(double f1_hz, double u1_v) const {
  requirePositive("supply_frequency", f1_hz);
  const double omega1 = 2 * pi * f1_hz, x = omega1 * l_, z = std::sqrt(r1_ * r1_ + x * x);
  Breakdown b;
  b.slip = r2_ / z;
  b.torque_nm = 3.0 * s_.pole_pairs * u1_v * u1_v / (2.0 * omega1 * (r1_ + z));
  b.slip_frequency_hz = b.slip * f1_hz;
  b.rotor_speed_rad_s = (1.0 - b.slip) * omega1 / s_.pole_pairs;
  return b;
}

double SupplyMotor::controllerBreakdownTorque(double f1_hz) const {
  requirePositive("supply_frequency", f1_hz);
  return breakdownUnchecked(f1_hz);
}

double SupplyMotor::breakdownUnchecked(double f1_hz) const {
  if (f1_hz <= s_.base_frequency_hz) return ck_base_;
  const double psi = s_.base_phase_voltage_v / (2 * pi * f1_hz);
  return 3.0 * s_.pole_pairs * psi * psi / (2.0 * l_);
}

double SupplyMotor::slipUnchecked(double torque_nm, double ck) const {
  // u = L omega2 / R2 solves C u^2 - 2 C_k u + C = 0; the stable root, in the form without
  // cancellation at small C: u = C / (C_k + sqrt(C_k^2 - C^2)).
  const double u = std::abs(torque_nm) >= ck ? std::copysign(1.0, torque_nm)
                                             : torque_nm / (ck + std::sqrt(ck * ck - torque_nm * torque_nm));
  return u * slip_bound_hz_;
}

double SupplyMotor::slipFrequencyFor(double torque_nm, double f1_hz) const {
  requireFinite("torque", torque_nm);
  return slipUnchecked(torque_nm, controllerBreakdownTorque(f1_hz));
}

double SupplyMotor::slipFrequencyBound() const { return slip_bound_hz_; }

double SupplyMotor::controlledFrequency(double torque_nm, double rotor_speed_rad_s) const {
  requireFinite("rotor_speed", rotor_speed_rad_s);
  requireFinite("torque", torque_nm);
  const double f_rotor = s_.pole_pairs * rotor_speed_rad_s / (2 * pi);
  const auto positive = [](double f1) {
    requireInDomain(f1 > 0, "supply_frequency", f1,
                    "the controller's supply frequency > 0 (rotor speed and torque give f1 = p Omega / 2 pi + f2 > 0)");
    return f1;
  };
  // Below the base frequency the flux is the base one whatever f1: one pass is exact (the
  // start-up's controller calls this in every right-hand side).
  if (f_rotor + slip_bound_hz_ <= s_.base_frequency_hz) return positive(f_rotor + slipUnchecked(torque_nm, ck_base_));
  // Above it the flux, and so f2, depends on f1, where f2 << f1: the fixed point contracts by
  // |df2/df1| = 2 f2 / f1 << 1.
  constexpr double kFrequencyTol_hz = 1e-12;
  constexpr int kMaxIterations = 50;
  double f1 = std::max(f_rotor, s_.base_frequency_hz * 1e-3);
  for (int k = 0; k < kMaxIterations; ++k) {
    const double next = f_rotor + slipUnchecked(torque_nm, breakdownUnchecked(std::max(f1, s_.base_frequency_hz * 1e-3)));
    if (std::abs(next - f1) <= kFrequencyTol_hz * std::max(1.0, std::abs(next))) return positive(next);
    f1 = next;
  }
  throw ConvergenceError("the slip-frequency controller's supply frequency (fixed point in f1)");
}

}  // namespace wheelset
