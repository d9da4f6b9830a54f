#pragma once
// One description of an analysis case (what to compute), shared by the CLI, the optimiser and
// the server: the parameter set and its overrides, the wheelset's wear and crown position, the
// track and its damping model, the roughness excitation, the drive overrides and the operating
// point. Validated once; read from and written to JSON, so that every result can carry the
// exact case that produced it. The models are assembled from it by case_models.hpp, never by
// a front-end.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/contact/creep_force.hpp"
#include "wheelset/vertical/track.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset {

/// Where the drive works (MODEL.md §5):
///  - adhesion-limit: the motor's regime sits on the adhesion limit (the thesis's forced-response
///    case). Without static_friction, mu_s is chosen so that this limit carries exactly the
///    nominal torque (the reference case); with it, the speed follows from the motor.
///  - nominal-torque: the rotor at its nominal speed, the ascending-branch creepage carrying the
///    nominal torque at static_friction (default 0.55: the thesis's stable-branch cases).
///  - creepage-ratio: the speed at which the motor balances creepage_ratio x the adhesion-limit
///    creepage (> 1: on the descending branch).
///  - speed: the given running speed, the lowest-creepage (ascending) regime there.
enum class OperatingPointKind { kAdhesionLimit, kNominalTorque, kCreepageRatio, kSpeed };
std::string_view toString(OperatingPointKind k);
OperatingPointKind parseOperatingPointKind(std::string_view text, std::string_view field = "operating_point");

enum class MotorModel { kKloss, kCircuit };
std::string_view toString(MotorModel m);
MotorModel parseMotorModel(std::string_view text, std::string_view field = "motor");

/// The version of AnalysisCase's JSON form: raised when a field changes meaning, is renamed or
/// is regrouped, with a reader for the older form in fromJson.
inline constexpr int kCaseJsonVersion = 1;

struct AnalysisCase {
  // Parameter set: the embedded reference, or a parameter file (every key), plus overrides of
  // any of its keys by name (SI values in the key's unit).
  std::string parameter_file;                 // "" = the embedded reference set
  std::map<std::string, double> overrides;    // key -> value
  // Wheelset.
  WearState wear = WearState::kNew;
  std::optional<double> crown_position_m;     // b from the end next to wheel 1; the set's if unset
  // Track and vertical model.
  PadPreset pads = PadPreset::kRigid;
  TrackDamping track_damping = TrackDamping::kHysteretic;
  bool vertical_undamped = false;             // no track, suspension or modal damping
  int elastic_modes = 2;                      // elastic wheelset modes in the vertical model
  // Roughness excitation.
  std::string roughness_file;                 // "" = the embedded roughness table
  std::string roughness_column = "CNOSSOS_M_dB";
  double roughness_level_offset_db = 0.0;     // added to every level (bands and long waves)
  std::uint64_t seed = 1;                     // rail phases
  bool equal_phases = false;                  // same phases on both rails
  double line_spacing_hz = 0.25;              // df of the load lines
  double max_frequency_hz = 1000.0;           // highest load line
  // Drive.
  RailCondition rail_condition = RailCondition::kDry;
  std::optional<double> coupling_damping_degree;  // zeta_a; the set's if unset
  std::optional<double> guidance_damping_degree;  // zeta_y; the set's if unset
  std::optional<double> guidance_stiffness_n_m;   // k_y per axle box; the set's if unset
  bool drive_undamped = false;                // coupling, guidance and torsion modal damping zero
  MotorModel motor = MotorModel::kKloss;
  double stator_resistance_ratio = 0.0;       // circuit motor: R1 / X (>= 0)
  // Operating point.
  OperatingPointKind operating_point = OperatingPointKind::kAdhesionLimit;
  std::optional<double> static_friction;      // mu_s = mu_0 (see OperatingPointKind)
  std::optional<double> creepage_ratio;       // creepage-ratio only
  std::optional<double> speed_m_s;            // speed only
  // Time-domain forced response.
  double duration_s = 30.0;                   // simulated, including the transient
  double transient_s = 4.0;                   // discarded (rounded up to whole load periods)
  double time_step_s = 2.5e-4;                // RK4 step, the library's accuracy-chosen default
                                              // (test_forced_step); rounded down to divide 1/df

  /// Every rule of every field; ValidationError names "case.<field>", the value and the rule.
  void validate() const;
  /// The case as JSON (every field, unset optionals as null), with "case_version":
  /// kCaseJsonVersion, the form of the fields.
  nlohmann::json toJson() const;
  /// Reads a case; absent fields keep their defaults, an unknown field is an error. A case
  /// without "case_version" is of the current form (every file written before it existed is);
  /// another version than kCaseJsonVersion is refused, naming it, instead of being misread.
  static AnalysisCase fromJson(const nlohmann::json& j);
  /// Reads a case from JSON text (a --case file); text that is not JSON, or holds a number
  /// beyond double's range, is a ValidationError naming "case" like any other bad case.
  static AnalysisCase fromJsonText(std::string_view text);

  /// Numeric fields a study or an optimiser may vary, by their JSON name.
  static const std::vector<std::string>& numericFields();
  /// Sets a numeric field by its JSON name, or else a parameter-file key (an override; the
  /// optional viscous track damping keys may be set on a set that lacks them).
  /// ValidationError for a name that is neither.
  void set(const std::string& name, double value);
  /// The value of a numeric field or of a parameter key as this case resolves it (an absent
  /// viscous track damping key: the matched coefficient, the ballast one for the case's pads).
  double get(const std::string& name) const;
};

}  // namespace wheelset
