#include "option_names.hpp"

#include <map>

namespace wheelset::cli {

std::string optionForField(const std::string& field) {
  static const std::map<std::string, std::string> kOptions = {
      {"drive.speed", "--speed"},
      {"speed", "--speed"},
      {"forced.time_step", "--time-step"},
      {"forced.transient", "--transient"},
      {"forced.record", "--duration"},
      {"free_motion.duration", "--duration"},
      {"free_motion.perturbation", "--perturbation"},
      {"hopf.degrees", "--degrees"},
      {"drive.coupling_damping_degree", "--coupling-damping"},
      {"drive.guidance_damping_degree", "--guidance-damping"},
      {"drive.guidance_stiffness", "--guidance-stiffness"},
      {"mu_s", "--mu-s"},
      {"creepage_ratio", "--creepage-ratio"},
      {"lines.df", "--df"},
      {"lines.f_max", "--fmax"},
      {"time.duration", "--duration"},
      {"time.sample_rate", "--sample-rate"},
      {"axle.crown_position", "--crown-position"},
      {"loss_factor", "--loss-factor"},
      {"case.crown_position_m", "--crown-position"},
      {"case.static_friction", "--mu-s"},
      {"case.coupling_damping_degree", "--coupling-damping"},
      {"case.guidance_damping_degree", "--guidance-damping"},
      {"case.guidance_stiffness_n_m", "--guidance-stiffness"},
      {"case.speed_m_s", "--speed"},
      {"case.creepage_ratio", "--creepage-ratio"},
      {"case.line_spacing_hz", "--df"},
      {"case.max_frequency_hz", "--fmax"},
      {"case.duration_s", "--duration"},
      {"case.transient_s", "--transient"},
      {"case.time_step_s", "--time-step"},
      {"case.roughness_level_offset_db", "--roughness-offset"},
      {"case.stator_resistance_ratio", "--stator-resistance-ratio"},
      {"case.elastic_modes", "--modes"},
      {"study.variables", "--variable"},
  };
  // List elements keep their index: hopf.degrees[3] -> --degrees[3].
  const auto bracket = field.find('[');
  const std::string base = field.substr(0, bracket);
  const auto it = kOptions.find(base);
  if (it == kOptions.end()) return "";
  return it->second + (bracket == std::string::npos ? "" : field.substr(bracket));
}

ValidationError withOptionName(const ValidationError& e) {
  const std::string option = optionForField(e.field());
  if (option.empty()) return e;
  return e.renamed(option + " (" + e.field() + ")");
}

}  // namespace wheelset::cli
