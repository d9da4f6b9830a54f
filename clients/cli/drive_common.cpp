#include "drive_common.hpp"

#include "wheelset/validation.hpp"

namespace wheelset::cli {

std::set<std::string> driveOptionNames() {
  return {"params", "wear", "crown-position", "condition", "mu-s", "speed", "coupling-damping", "guidance-damping",
          "guidance-stiffness", "creepage-ratio", "motor", "stator-resistance-ratio", "out-dir"};
}

std::set<std::string> driveFlagNames() { return {"json", "undamped"}; }

RailCondition railCondition(const Args& a) { return parseRailCondition(a.text("condition", "dry"), "--condition"); }

DriveModel driveModel(const Args& a, const ParameterTable& t) {
  WheelsetParameters w = loadWheelset(a, t);
  DriveParameters d = DriveParameters::fromTable(t);
  d.coupling_damping_degree = a.number("coupling-damping", d.coupling_damping_degree);
  d.guidance_damping_degree = a.number("guidance-damping", d.guidance_damping_degree);
  d.guidance_stiffness_n_m = a.number("guidance-stiffness", d.guidance_stiffness_n_m);
  d.speed_m_s = a.number("speed", d.speed_m_s);
  if (a.flag("undamped")) {
    d.coupling_damping_degree = d.guidance_damping_degree = 0.0;
    w.modal_damping_ratio = 0.0;
  }
  PolachParameters p = PolachParameters::fromTable(t, railCondition(a));
  if (a.has("mu-s")) p = p.withStaticFriction(a.number("mu-s", 0.0));
  DriveModel m(w, d, MotorParameters::fromTable(t), p, ContactParameters::fromTable(t));
  const std::string motor = a.text("motor", "kloss");
  if (motor != "kloss" && motor != "circuit") throw ValidationError("--motor", "'" + motor + "'", "--motor is kloss or circuit");
  if (motor == "circuit") {
    // The circuit that reproduces the Kloss data with R1 = 0, plus R1 = ratio X. The torque
    // then depends on R1/X only (R2 and X scale together with U^2 / p).
    auto c = EquivalentCircuitMotor::matchingKloss(m.motor(), 2, 1000.0);
    c.stator_resistance_ohm = a.number("stator-resistance-ratio", 0.0) * c.leakage_reactance_ohm;
    m = m.withMotorCircuit(c);
  } else if (a.has("stator-resistance-ratio")) {
    throw ValidationError("--stator-resistance-ratio", a.text("stator-resistance-ratio", ""), "goes with --motor circuit");
  }
  if (!a.has("creepage-ratio")) return m;
  if (a.has("speed")) throw ValidationError("--speed", a.text("speed", ""), "--speed and --creepage-ratio exclude each other");
  d.speed_m_s = speedAtCreepageRatio(m, a.number("creepage-ratio", 1.0));
  return m.withDrive(d);
}

StationaryRegime chosenRegime(const Args& a, const DriveModel& m) {
  const auto regimes = stationaryRegimes(m);
  if (regimes.empty()) throw ValidationError("--speed", formatValue(m.speed()), "a stationary regime exists at this speed");
  const double target = a.number("creepage-ratio", 0.0) * m.creep().requireAdhesionLimit(m.speed(), m.staticLoad()).creepage;
  const StationaryRegime* best = &regimes.front();
  for (const auto& r : regimes)
    if (std::abs(r.creepage - target) < std::abs(best->creepage - target)) best = &r;
  return *best;
}

nlohmann::json regimeJson(const StationaryRegime& r) {
  return {{"creepage", r.creepage},
          {"speed_m_s", r.speed_m_s},
          {"speed_kmh", r.speed_m_s * 3.6},
          {"wheel_speed_rad_s", r.wheel_speed_rad_s},
          {"rotor_speed_rad_s", r.rotor_speed_rad_s},
          {"wheelset_torque_nm", r.wheelset_torque_nm},
          {"motor_torque_nm", r.motor_torque_nm},
          {"friction_force_n", r.friction_force_n},
          {"creep_slope_n", r.creep_slope_n},
          {"branch", r.branch()},
          {"efficiency", r.efficiency},
          {"torque_residual_nm", r.residual_nm}};
}

nlohmann::json stabilityJson(const StabilityResult& s) {
  nlohmann::json j = {{"classification", std::string(toString(s.classification))}, {"max_real_part_per_s", s.max_real_part}};
  j["modes"] = nlohmann::json::array();
  for (const auto& m : s.modes)
    j["modes"].push_back({{"kind", m.kind},
                          {"frequency_hz", m.frequency_hz},
                          {"damping_ratio", m.damping_ratio},
                          {"eigenvalue_re", m.eigenvalue.real()},
                          {"eigenvalue_im", m.eigenvalue.imag()}});
  return j;
}

}  // namespace wheelset::cli
