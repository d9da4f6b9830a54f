#include "case_options.hpp"

#include <fstream>
#include <sstream>

#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

std::set<std::string> driveCaseOptionNames() {
  return {"case", "params", "set", "wear", "crown-position", "condition", "mu-s", "speed", "creepage-ratio",
          "operating-point", "coupling-damping", "guidance-damping", "guidance-stiffness", "motor",
          "stator-resistance-ratio", "out-dir"};
}

std::set<std::string> caseOptionNames() {
  std::set<std::string> o = driveCaseOptionNames();
  o.insert({"seed", "df", "fmax", "roughness", "roughness-column", "roughness-offset", "damping", "modes", "pads",
            "duration", "transient", "time-step"});
  return o;
}

std::set<std::string> caseFlagNames() { return {"json", "undamped", "equal-phases"}; }

AnalysisCase loadCaseFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ValidationError("--case", "'" + path + "'", "--case is a readable JSON file");
  std::stringstream text;
  text << f.rdbuf();
  try {
    return AnalysisCase::fromJsonText(text.str());
  } catch (const ValidationError& e) {
    if (e.field() != "case") throw;
    throw ValidationError("--case", "'" + path + "'", e.rule());  // the file as a whole is wrong
  }
}

AnalysisCase caseFromArgs(const Args& args, OperatingPointKind default_point, bool forced_options,
                          const std::set<std::string>& reserved) {
  // Options in `reserved` belong to the command's analysis (e.g. --fmax of a frequency grid).
  struct View {
    const Args& a;
    const std::set<std::string>& reserved;
    bool has(const std::string& n) const { return !reserved.count(n) && a.has(n); }
    bool flag(const std::string& n) const { return !reserved.count(n) && a.flag(n); }
    std::string text(const std::string& n, const std::string& f) const { return a.text(n, f); }
    double number(const std::string& n, double f) const { return a.number(n, f); }
    int integer(const std::string& n, int f) const { return a.integer(n, f); }
  } a{args, reserved};
  AnalysisCase c;
  if (a.has("case")) c = loadCaseFile(a.text("case", ""));
  else c.operating_point = default_point;
  if (a.has("params")) c.parameter_file = a.text("params", "");
  if (a.has("set")) {
    // --set KEY=VALUE[,KEY=VALUE...]: parameter-file keys or numeric case fields.
    std::stringstream list(a.text("set", ""));
    for (std::string item; std::getline(list, item, ',');) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) throw ValidationError("--set", "'" + item + "'", "--set takes KEY=VALUE items");
      const Args one({"--" + item.substr(0, eq), item.substr(eq + 1)}, {item.substr(0, eq)}, {});
      c.set(item.substr(0, eq), one.number(item.substr(0, eq), 0.0));
    }
  }
  if (a.has("wear")) c.wear = parseWearState(a.text("wear", ""), "--wear");
  if (a.has("crown-position")) c.crown_position_m = a.number("crown-position", 0.0);
  if (a.has("condition")) c.rail_condition = parseRailCondition(a.text("condition", ""), "--condition");
  if (a.has("mu-s")) c.static_friction = a.number("mu-s", 0.0);
  if (a.has("coupling-damping")) c.coupling_damping_degree = a.number("coupling-damping", 0.0);
  if (a.has("guidance-damping")) c.guidance_damping_degree = a.number("guidance-damping", 0.0);
  if (a.has("guidance-stiffness")) c.guidance_stiffness_n_m = a.number("guidance-stiffness", 0.0);
  if (a.flag("undamped")) c.drive_undamped = true;
  if (a.has("motor")) c.motor = parseMotorModel(a.text("motor", ""), "--motor");
  if (a.has("stator-resistance-ratio")) c.stator_resistance_ratio = a.number("stator-resistance-ratio", 0.0);
  if (forced_options) {
    if (a.has("seed")) {
      const int seed = a.integer("seed", 1);
      require(seed >= 0, "--seed", seed, "--seed >= 0");
      c.seed = static_cast<std::uint64_t>(seed);
    }
    if (a.flag("equal-phases")) c.equal_phases = true;
    if (a.has("df")) c.line_spacing_hz = a.number("df", 0.0);
    if (a.has("fmax")) c.max_frequency_hz = a.number("fmax", 0.0);
    if (a.has("roughness")) c.roughness_file = a.text("roughness", "");
    if (a.has("roughness-column")) c.roughness_column = a.text("roughness-column", "");
    if (a.has("roughness-offset")) c.roughness_level_offset_db = a.number("roughness-offset", 0.0);
    if (a.has("damping")) c.track_damping = parseTrackDamping(a.text("damping", ""), "--damping");
    if (a.has("modes")) c.elastic_modes = a.integer("modes", 2);
    if (a.has("duration")) c.duration_s = a.number("duration", 0.0);
    if (a.has("transient")) c.transient_s = a.number("transient", 0.0);
    if (a.has("time-step")) c.time_step_s = a.number("time-step", 0.0);
  }
  // The operating point: explicit, or implied by --speed / --creepage-ratio.
  if (a.has("speed") && a.has("creepage-ratio"))
    throw ValidationError("--speed", a.text("speed", ""), "--speed and --creepage-ratio exclude each other");
  if (a.has("operating-point")) c.operating_point = parseOperatingPointKind(a.text("operating-point", ""), "--operating-point");
  else if (a.has("speed")) c.operating_point = OperatingPointKind::kSpeed;
  else if (a.has("creepage-ratio")) c.operating_point = OperatingPointKind::kCreepageRatio;
  if (c.operating_point != OperatingPointKind::kSpeed) c.speed_m_s.reset();
  if (c.operating_point != OperatingPointKind::kCreepageRatio) c.creepage_ratio.reset();
  if (a.has("speed")) c.speed_m_s = a.number("speed", 0.0);
  if (a.has("creepage-ratio")) c.creepage_ratio = a.number("creepage-ratio", 0.0);
  if (c.operating_point == OperatingPointKind::kSpeed && !c.speed_m_s)
    c.speed_m_s = parameterTable(c).entry("drive.nominal_speed").value;
  c.validate();
  return c;
}

}  // namespace wheelset::cli
