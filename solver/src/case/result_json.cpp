#include "wheelset/case/result_json.hpp"

namespace wheelset {

nlohmann::json wheelsetJson(const WheelsetParameters& p, const ParameterTable& t) {
  return {{"parameter_file", t.origin()},
          {"wear", std::string(toString(p.wear))},
          {"wheel_radius_m", p.wheelRadius()},
          {"wheel_axial_inertia_kgm2", p.wheelAxialInertia()},
          {"wheel_mass_kg", p.wheelMass()},
          {"crown_position_m", p.crown_position_m},
          {"axle_length_m", p.axle_length_m},
          {"wheel_positions_m", {p.wheel1Position(), p.wheel2Position()}}};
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

nlohmann::json limitCycleJson(const LimitCycle& c) {
  return {{"state", c.state},
          {"mode", c.mode},
          {"frequency_hz", c.frequency_hz},
          {"rebound_amplitude_m", c.rebound_amplitude_m},
          {"twist_amplitude_rad", c.twist_amplitude_rad},
          {"traction_amplitude_n", c.traction_amplitude_n},
          {"growth_rate_per_s", c.growth_rate_per_s}};
}

}  // namespace wheelset
