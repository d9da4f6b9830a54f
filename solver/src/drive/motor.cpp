#include "wheelset/drive/motor.hpp"

#include <numbers>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

void MotorParameters::validate() const {
  requirePositive("drive.nominal_wheelset_torque", nominal_wheelset_torque_nm);
  requirePositive("drive.gear_ratio", gear_ratio);
  requireFinite("motor.breakdown_torque_ratio", breakdown_torque_ratio);
  require(breakdown_torque_ratio > 1.0, "motor.breakdown_torque_ratio", breakdown_torque_ratio,
          "motor.breakdown_torque_ratio > 1 (the nominal point lies below breakdown)");
  requireInOpenRange("motor.nominal_slip", nominal_slip, 0.0, 1.0);
  requirePositive("drive.nominal_speed", nominal_speed_m_s);
  requirePositive("wheel.radius_new", reference_wheel_radius_m);
}

MotorParameters MotorParameters::fromTable(const ParameterTable& t) {
  MotorParameters p;
  p.nominal_wheelset_torque_nm = t.get("drive.nominal_wheelset_torque", "N*m");
  p.gear_ratio = t.get("drive.gear_ratio", "1");
  p.breakdown_torque_ratio = t.get("motor.breakdown_torque_ratio", "1");
  p.nominal_slip = t.get("motor.nominal_slip", "1");
  p.nominal_speed_m_s = t.get("drive.nominal_speed", "m/s");
  p.reference_wheel_radius_m = t.get("wheel.radius_new", "m");
  p.validate();
  return p;
}

KlossMotor::KlossMotor(const MotorParameters& p) : p_(p) {
  p_.validate();
  const double c = p_.breakdown_torque_ratio;
  omega_sync_ = p_.gear_ratio * p_.nominal_speed_m_s / (p_.reference_wheel_radius_m * (1.0 - p_.nominal_slip));
  s_k_ = p_.nominal_slip * (c + std::sqrt(c * c - 1.0));
  c_k_ = c * p_.nominal_wheelset_torque_nm / p_.gear_ratio;
}

void EquivalentCircuitMotor::validate() const {
  require(pole_pairs >= 1, "motor.pole_pairs", pole_pairs, "motor.pole_pairs >= 1");
  requirePositive("motor.phase_voltage", phase_voltage_v);
  requirePositive("motor.supply_frequency", supply_frequency_hz);
  requireNonNegative("motor.stator_resistance", stator_resistance_ohm);
  requirePositive("motor.rotor_resistance", rotor_resistance_ohm);
  requirePositive("motor.leakage_reactance", leakage_reactance_ohm);
}

double EquivalentCircuitMotor::synchronousSpeed() const { return 2 * pi * supply_frequency_hz / pole_pairs; }

EquivalentCircuitMotor EquivalentCircuitMotor::matchingKloss(const KlossMotor& m, int pole_pairs, double u) {
  EquivalentCircuitMotor c;
  c.pole_pairs = pole_pairs;
  c.phase_voltage_v = u;
  c.supply_frequency_hz = m.synchronousSpeed() * pole_pairs / (2 * pi);
  c.stator_resistance_ohm = 0.0;
  const double omega1 = 2 * pi * c.supply_frequency_hz;
  c.leakage_reactance_ohm = 3.0 * pole_pairs * u * u / (2.0 * omega1 * m.breakdownTorque());
  c.rotor_resistance_ohm = m.breakdownSlip() * c.leakage_reactance_ohm;
  c.validate();
  return c;
}

}  // namespace wheelset
