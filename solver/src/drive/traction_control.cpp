#include "wheelset/drive/traction_control.hpp"

#include <algorithm>
#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

void TractionCharacteristic::validate() const {
  requirePositive("drive.nominal_wheelset_torque", nominal_wheelset_torque_nm);
  requirePositive("drive.nominal_speed", base_speed_m_s);
  requireFinite("demand", demand_ratio);
  require(demand_ratio > 0 && demand_ratio <= 2.5, "demand", demand_ratio,
          "0 < demand <= 2.5 (a fraction of the nominal torque, below the motor's breakdown)");
}

TractionCharacteristic TractionCharacteristic::fromTable(const ParameterTable& t) {
  TractionCharacteristic d;
  d.nominal_wheelset_torque_nm = t.get("drive.nominal_wheelset_torque", "N*m");
  d.base_speed_m_s = t.get("drive.nominal_speed", "m/s");
  d.demand_ratio = t.get("control.start_torque_ratio", "1");
  namingAsTyped([&] { d.validate(); }, {{"demand", "control.start_torque_ratio"}});
  return d;
}

double TractionCharacteristic::demand(double speed_m_s) const {
  return std::min(demand_ratio * nominal_wheelset_torque_nm, nominal_wheelset_torque_nm * base_speed_m_s / speed_m_s);
}

void ControlParameters::validate() const {
  requirePositive("control.speed_filter_time_constant", speed_filter_time_constant_s);
  requireNonNegative("control.torque_ramp_time", torque_ramp_time_s);
  requirePositive("control.anti_slip_creepage", anti_slip_creepage);
  requirePositive("control.anti_slip_creepage_rate", anti_slip_creepage_rate_per_s);
  requirePositive("control.anti_slip_reduction_rate", anti_slip_reduction_rate_per_s);
  requirePositive("control.anti_slip_recovery_rate", anti_slip_recovery_rate_per_s);
  requireFinite("control.anti_slip_min_factor", anti_slip_min_factor);
  require(anti_slip_min_factor >= 0 && anti_slip_min_factor < 1, "control.anti_slip_min_factor", anti_slip_min_factor,
          "0 <= control.anti_slip_min_factor < 1");
}

ControlParameters ControlParameters::fromTable(const ParameterTable& t) {
  ControlParameters p;
  p.speed_filter_time_constant_s = t.get("control.speed_filter_time_constant", "s");
  p.torque_ramp_time_s = t.get("control.torque_ramp_time", "s");
  p.anti_slip_creepage = t.get("control.anti_slip_creepage", "1");
  p.anti_slip_creepage_rate_per_s = t.get("control.anti_slip_creepage_rate", "1/s");
  p.anti_slip_reduction_rate_per_s = t.get("control.anti_slip_reduction_rate", "1/s");
  p.anti_slip_recovery_rate_per_s = t.get("control.anti_slip_recovery_rate", "1/s");
  p.anti_slip_min_factor = t.get("control.anti_slip_min_factor", "1");
  p.validate();
  return p;
}

void TorqueHarmonics::validate() const {
  requireFinite("converter.harmonic6_amplitude", order6_amplitude);
  require(order6_amplitude >= 0 && order6_amplitude < 1, "converter.harmonic6_amplitude", order6_amplitude,
          "0 <= converter.harmonic6_amplitude < 1 (a fraction of the mean torque)");
  requireFinite("converter.harmonic12_amplitude", order12_amplitude);
  require(order12_amplitude >= 0 && order12_amplitude < 1, "converter.harmonic12_amplitude", order12_amplitude,
          "0 <= converter.harmonic12_amplitude < 1 (a fraction of the mean torque)");
  require(order6_amplitude + order12_amplitude < 1, "converter.harmonic6_amplitude", order6_amplitude,
          "converter.harmonic6_amplitude + converter.harmonic12_amplitude < 1 (the torque keeps its sign)");
}

TorqueHarmonics TorqueHarmonics::fromTable(const ParameterTable& t) {
  TorqueHarmonics h;
  h.order6_amplitude = t.get("converter.harmonic6_amplitude", "1");
  h.order12_amplitude = t.get("converter.harmonic12_amplitude", "1");
  h.validate();
  return h;
}

DriveModel onSupply(const DriveModel& base, const SupplyMotor& motor, double f1_hz, double u1_v) {
  return base.withMotorCircuit(motor.atSupply(f1_hz, u1_v));
}

ControlledRegime controlledRegime(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                                  double speed_m_s) {
  demand.validate();
  return controlledRegimeAtTorque(base, motor, demand.demand(speed_m_s), speed_m_s);
}

ControlledRegime controlledRegimeAtTorque(const DriveModel& base, const SupplyMotor& motor, double demand_nm,
                                          double speed_m_s) {
  requirePositive("demand_torque", demand_nm);
  DriveParameters d = base.drive();
  d.speed_m_s = speed_m_s;
  const DriveModel at_speed = base.withDrive(d);
  const std::vector<StationaryRegime> carrying = regimesAtTorque(at_speed, demand_nm);
  const auto ascending = std::find_if(carrying.begin(), carrying.end(), [](const StationaryRegime& r) { return r.ascending; });
  requireInDomain(ascending != carrying.end(), "speed", speed_m_s,
                  "the traction characteristic's demand " + formatValue(demand_nm) +
                      " N m is below the adhesion limit at this speed (else no stable regime carries it)");
  const double i = at_speed.gearRatio();
  const double rotor = i * speed_m_s * (1.0 + ascending->creepage) / at_speed.wheelRadius();
  const double f1 = motor.controlledFrequency(demand_nm / i, rotor), u1 = motor.voltage(f1);
  DriveModel on_supply = onSupply(at_speed, motor, f1, u1);
  // The motor on that supply against the creep forces: with R1 = 0 the controller's model is the
  // motor and the regime is the one above; with R1 > 0 the torque the circuit really develops.
  const std::vector<StationaryRegime> balanced = stationaryRegimes(on_supply);
  const StationaryRegime* best = nullptr;
  for (const StationaryRegime& r : balanced)
    if (r.ascending && (!best || std::abs(r.creepage - ascending->creepage) < std::abs(best->creepage - ascending->creepage)))
      best = &r;
  requireInDomain(best != nullptr, "speed", speed_m_s,
                  "the motor on the controller's supply balances the creep forces on the ascending branch");
  const double f2 = f1 - motor.polePairs() * best->rotor_speed_rad_s / (2 * std::numbers::pi);
  return ControlledRegime{speed_m_s, demand_nm, f1, u1, f2, std::move(on_supply), *best};
}

}  // namespace wheelset
