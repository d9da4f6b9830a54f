#include "wheelset/case/analysis_case.hpp"

#include <cmath>

#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/drive_forced_response.hpp"
#include "wheelset/drive/drive_model.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/vertical/track_damping_keys.hpp"

namespace wheelset {

std::string_view toString(OperatingPointKind k) {
  switch (k) {
    case OperatingPointKind::kAdhesionLimit: return "adhesion-limit";
    case OperatingPointKind::kNominalTorque: return "nominal-torque";
    case OperatingPointKind::kCreepageRatio: return "creepage-ratio";
    case OperatingPointKind::kSpeed: return "speed";
  }
  return "?";
}

OperatingPointKind parseOperatingPointKind(std::string_view text, std::string_view field) {
  for (auto k : {OperatingPointKind::kAdhesionLimit, OperatingPointKind::kNominalTorque,
                 OperatingPointKind::kCreepageRatio, OperatingPointKind::kSpeed})
    if (text == toString(k)) return k;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'",
                        std::string(field) + " is adhesion-limit, nominal-torque, creepage-ratio or speed");
}

std::string_view toString(MotorModel m) { return m == MotorModel::kKloss ? "kloss" : "circuit"; }

MotorModel parseMotorModel(std::string_view text, std::string_view field) {
  if (text == "kloss") return MotorModel::kKloss;
  if (text == "circuit") return MotorModel::kCircuit;
  throw ValidationError(std::string(field), "'" + std::string(text) + "'", std::string(field) + " is kloss or circuit");
}

namespace {

constexpr int kMaxElasticModes = 10;

void requireUnset(const std::optional<double>& v, const char* field, OperatingPointKind k) {
  if (v)
    throw ValidationError(field, formatValue(*v),
                          std::string(field) + " does not apply to operating point " + std::string(toString(k)));
}

// Numeric fields by JSON name, as pointers into a case: plain doubles and optionals.
struct NumericField {
  const char* name;
  double AnalysisCase::*plain = nullptr;
  std::optional<double> AnalysisCase::*optional = nullptr;
  const char* table_key = nullptr;  // the parameter key that supplies an unset optional
};

const std::vector<NumericField>& numericTable() {
  static const std::vector<NumericField> t = {
      {"crown_position_m", nullptr, &AnalysisCase::crown_position_m, "axle.crown_position"},
      {"roughness_level_offset_db", &AnalysisCase::roughness_level_offset_db},
      {"line_spacing_hz", &AnalysisCase::line_spacing_hz},
      {"max_frequency_hz", &AnalysisCase::max_frequency_hz},
      {"coupling_damping_degree", nullptr, &AnalysisCase::coupling_damping_degree, "drive.coupling_damping_degree"},
      {"guidance_damping_degree", nullptr, &AnalysisCase::guidance_damping_degree, "drive.guidance_damping_degree"},
      {"guidance_stiffness_n_m", nullptr, &AnalysisCase::guidance_stiffness_n_m, "drive.guidance_stiffness"},
      {"stator_resistance_ratio", &AnalysisCase::stator_resistance_ratio},
      {"static_friction", nullptr, &AnalysisCase::static_friction},
      {"creepage_ratio", nullptr, &AnalysisCase::creepage_ratio},
      {"speed_m_s", nullptr, &AnalysisCase::speed_m_s},
      {"duration_s", &AnalysisCase::duration_s},
      {"transient_s", &AnalysisCase::transient_s},
      {"time_step_s", &AnalysisCase::time_step_s},
  };
  return t;
}

const NumericField* findNumeric(const std::string& name) {
  for (const auto& f : numericTable())
    if (name == f.name) return &f;
  return nullptr;
}

}  // namespace

void AnalysisCase::validate() const {
  for (const auto& [key, value] : overrides) requireFinite("case.overrides." + key, value);
  if (crown_position_m) requirePositive("case.crown_position_m", *crown_position_m);
  require(elastic_modes >= 0 && elastic_modes <= kMaxElasticModes, "case.elastic_modes", elastic_modes,
          "0 <= case.elastic_modes <= " + std::to_string(kMaxElasticModes));
  require(!roughness_column.empty(), "case.roughness_column", 0.0, "case.roughness_column is not empty");
  requireInClosedRange("case.roughness_level_offset_db", roughness_level_offset_db, -60.0, 60.0);
  requirePositive("case.line_spacing_hz", line_spacing_hz);
  requirePositive("case.max_frequency_hz", max_frequency_hz);
  require(max_frequency_hz >= line_spacing_hz, "case.max_frequency_hz", max_frequency_hz,
          "case.max_frequency_hz >= case.line_spacing_hz");
  // The excitation's line grid (LineGrid::validate), named by the case's fields.
  require(max_frequency_hz / line_spacing_hz <= LineGrid::kMaxLines, "case.max_frequency_hz", max_frequency_hz,
          "case.max_frequency_hz / case.line_spacing_hz <= " + formatValue(LineGrid::kMaxLines) + " lines (= " +
              formatValue(LineGrid::kMaxLines * line_spacing_hz) + " Hz at this spacing)");
  if (coupling_damping_degree) requireInClosedRange("case.coupling_damping_degree", *coupling_damping_degree, 0.0, 0.99);
  if (guidance_damping_degree) requireInClosedRange("case.guidance_damping_degree", *guidance_damping_degree, 0.0, 0.99);
  if (guidance_stiffness_n_m) requirePositive("case.guidance_stiffness_n_m", *guidance_stiffness_n_m);
  requireNonNegative("case.stator_resistance_ratio", stator_resistance_ratio);
  if (motor == MotorModel::kKloss)
    require(stator_resistance_ratio == 0.0, "case.stator_resistance_ratio", stator_resistance_ratio,
            "case.stator_resistance_ratio applies to motor circuit only");
  if (static_friction) requireInOpenRange("case.static_friction", *static_friction, 0.0, 1.0 + 1e-12);
  switch (operating_point) {
    case OperatingPointKind::kAdhesionLimit:
    case OperatingPointKind::kNominalTorque:
      requireUnset(creepage_ratio, "case.creepage_ratio", operating_point);
      requireUnset(speed_m_s, "case.speed_m_s", operating_point);
      break;
    case OperatingPointKind::kCreepageRatio:
      require(creepage_ratio.has_value(), "case.creepage_ratio", NAN, "case.creepage_ratio is given (operating point creepage-ratio)");
      requirePositive("case.creepage_ratio", *creepage_ratio);
      requireUnset(speed_m_s, "case.speed_m_s", operating_point);
      break;
    case OperatingPointKind::kSpeed:
      require(speed_m_s.has_value(), "case.speed_m_s", NAN, "case.speed_m_s is given (operating point speed)");
      requireFinite("case.speed_m_s", *speed_m_s);
      require(*speed_m_s >= DriveParameters::kMinRunningSpeed_m_s, "case.speed_m_s", *speed_m_s,
              "case.speed_m_s >= " + formatValue(DriveParameters::kMinRunningSpeed_m_s) + " m/s");
      requireUnset(creepage_ratio, "case.creepage_ratio", operating_point);
      break;
  }
  requirePositive("case.duration_s", duration_s);
  requireNonNegative("case.transient_s", transient_s);
  require(duration_s > transient_s, "case.duration_s", duration_s, "case.duration_s > case.transient_s");
  requirePositive("case.time_step_s", time_step_s);
  require(time_step_s <= ForcedResponseOptions::kMaxTimeStep_s, "case.time_step_s", time_step_s,
          "case.time_step_s <= " + formatValue(ForcedResponseOptions::kMaxTimeStep_s) +
              " s (the step-convergence limit of the RK4 forced response)");
}

nlohmann::json AnalysisCase::toJson() const {
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j = {
      {"case_version", kCaseJsonVersion},
      {"parameter_file", parameter_file},
      {"overrides", overrides},
      {"wear", std::string(toString(wear))},
      {"crown_position_m", opt(crown_position_m)},
      {"pads", std::string(toString(pads))},
      {"track_damping", std::string(toString(track_damping))},
      {"vertical_undamped", vertical_undamped},
      {"elastic_modes", elastic_modes},
      {"roughness_file", roughness_file},
      {"roughness_column", roughness_column},
      {"roughness_level_offset_db", roughness_level_offset_db},
      {"seed", seed},
      {"equal_phases", equal_phases},
      {"line_spacing_hz", line_spacing_hz},
      {"max_frequency_hz", max_frequency_hz},
      {"rail_condition", std::string(toString(rail_condition))},
      {"coupling_damping_degree", opt(coupling_damping_degree)},
      {"guidance_damping_degree", opt(guidance_damping_degree)},
      {"guidance_stiffness_n_m", opt(guidance_stiffness_n_m)},
      {"drive_undamped", drive_undamped},
      {"motor", std::string(toString(motor))},
      {"stator_resistance_ratio", stator_resistance_ratio},
      {"operating_point", std::string(toString(operating_point))},
      {"static_friction", opt(static_friction)},
      {"creepage_ratio", opt(creepage_ratio)},
      {"speed_m_s", opt(speed_m_s)},
      {"duration_s", duration_s},
      {"transient_s", transient_s},
      {"time_step_s", time_step_s},
  };
  return j;
}

namespace {

// A bad value as the error shows it: escaped to ASCII (so a cut never splits a UTF-8
// character) and cut at 40 characters (a whole document may stand where a number belongs).
std::string excerpt(const nlohmann::json& v) {
  std::string s = v.dump(-1, ' ', true);
  return s.size() <= 40 ? s : s.substr(0, 37) + "...";
}

// Typed readers that name the field on a type mismatch.
double number(const nlohmann::json& v, const std::string& field) {
  if (!v.is_number()) throw ValidationError("case." + field, excerpt(v), "case." + field + " is a number");
  return v.get<double>();
}
std::optional<double> optionalNumber(const nlohmann::json& v, const std::string& field) {
  if (v.is_null()) return std::nullopt;
  return number(v, field);
}
std::string text(const nlohmann::json& v, const std::string& field) {
  if (!v.is_string()) throw ValidationError("case." + field, excerpt(v), "case." + field + " is a string");
  return v.get<std::string>();
}
bool flag(const nlohmann::json& v, const std::string& field) {
  if (!v.is_boolean()) throw ValidationError("case." + field, excerpt(v), "case." + field + " is true or false");
  return v.get<bool>();
}

}  // namespace

AnalysisCase AnalysisCase::fromJson(const nlohmann::json& j) {
  if (!j.is_object()) throw ValidationError("case", excerpt(j), "the case is a JSON object");
  AnalysisCase c;
  const nlohmann::json known = c.toJson();
  for (const auto& [key, v] : j.items()) {
    if (!known.contains(key)) throw ValidationError("case." + key, excerpt(v), "a known case field");
    const std::string f = "case." + key;
    if (key == "case_version") {
      if (!v.is_number_integer() || v.get<long long>() != kCaseJsonVersion)
        throw ValidationError(f, excerpt(v), f + " is " + std::to_string(kCaseJsonVersion) +
                                                 ", the form this program reads (a newer program wrote it?)");
    } else if (key == "parameter_file") c.parameter_file = text(v, key);
    else if (key == "overrides") {
      if (!v.is_object()) throw ValidationError(f, excerpt(v), f + " is an object of key: value");
      for (const auto& [k, x] : v.items()) c.overrides[k] = number(x, key + "." + k);
    } else if (key == "wear") c.wear = parseWearState(text(v, key), f);
    else if (key == "pads") c.pads = parsePadPreset(text(v, key), f);
    else if (key == "track_damping") c.track_damping = parseTrackDamping(text(v, key), f);
    else if (key == "vertical_undamped") c.vertical_undamped = flag(v, key);
    else if (key == "elastic_modes") {
      const double n = number(v, key);
      require(n == std::floor(n), f, n, f + " is an integer");
      requireInClosedRange(f, n, 0, kMaxElasticModes);  // before the cast: 1e300 is no int
      c.elastic_modes = static_cast<int>(n);
    } else if (key == "roughness_file") c.roughness_file = text(v, key);
    else if (key == "roughness_column") c.roughness_column = text(v, key);
    else if (key == "seed") {
      if (!v.is_number_unsigned()) throw ValidationError(f, excerpt(v), f + " is a non-negative integer");
      c.seed = v.get<std::uint64_t>();
    } else if (key == "equal_phases") c.equal_phases = flag(v, key);
    else if (key == "rail_condition") c.rail_condition = parseRailCondition(text(v, key), f);
    else if (key == "drive_undamped") c.drive_undamped = flag(v, key);
    else if (key == "motor") c.motor = parseMotorModel(text(v, key), f);
    else if (key == "operating_point") c.operating_point = parseOperatingPointKind(text(v, key), f);
    else if (const NumericField* n = findNumeric(key)) {
      if (n->plain) c.*(n->plain) = number(v, key);
      else c.*(n->optional) = optionalNumber(v, key);
    }
  }
  c.validate();
  return c;
}

AnalysisCase AnalysisCase::fromJsonText(std::string_view text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range 406 (1e400)
    // The parser quotes the bytes it last read, which need not be UTF-8: keep printable ASCII.
    std::string why = e.what();
    for (char& ch : why)
      if (ch < 0x20 || ch > 0x7e) ch = '?';
    throw ValidationError("case", std::to_string(text.size()) + " bytes", "the case is valid JSON (" + why + ")");
  }
  return fromJson(j);
}

const std::vector<std::string>& AnalysisCase::numericFields() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& f : numericTable()) out.push_back(f.name);
    return out;
  }();
  return names;
}

void AnalysisCase::set(const std::string& name, double value) {
  if (const NumericField* f = findNumeric(name)) {
    if (f->plain) this->*(f->plain) = value;
    else this->*(f->optional) = value;
    return;
  }
  if (name == "seed") {
    // Below 2^64 (exact in double) the cast is defined; 1e300 would be undefined behaviour.
    require(value >= 0 && value < 0x1p64 && value == std::floor(value), "case.seed", value,
            "case.seed is an integer, 0 <= case.seed < 2^64");
    seed = static_cast<std::uint64_t>(value);
    return;
  }
  const ParameterTable t = baseParameterTable(*this);
  require(t.contains(name) || findViscousTrackDampingKey(name), name, value,
          "a numeric case field (" + std::to_string(numericFields().size()) + " of them) or a key of the parameter set");
  overrides[name] = value;
}

double AnalysisCase::get(const std::string& name) const {
  if (const NumericField* f = findNumeric(name)) {
    if (f->plain) return this->*(f->plain);
    if (const auto& v = this->*(f->optional)) return *v;
    if (f->table_key) return parameterTable(*this).entry(f->table_key).value;
    throw ValidationError("case." + name, "null", "case." + name + " is set (or resolved at evaluation)");
  }
  if (name == "seed") return static_cast<double>(seed);
  const ParameterTable t = parameterTable(*this);
  // An optional viscous damping key stands for the coefficient in use, given or matched.
  if (findViscousTrackDampingKey(name)) return resolvedViscousDamping(t, name, pads);
  require(t.contains(name), name, NAN, "a numeric case field or a key of the parameter set");
  return t.entry(name).value;
}

}  // namespace wheelset
