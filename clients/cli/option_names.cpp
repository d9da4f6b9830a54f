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
  return ValidationError(option + " (" + e.field() + ")", e.value(), e.rule());
}

}  // namespace wheelset::cli
