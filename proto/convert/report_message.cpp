#include "report_message.hpp"

#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::proto {

void toMessage(const AnalysisReport& r, const std::string& model_version, v1::AnalysisReport* out) {
  out->set_analysis(r.analysis);
  out->set_summary_json(r.summary.dump());
  out->set_model_version(model_version);
  for (const auto& w : r.warnings) out->add_warnings(w);
  for (const auto& f : r.files) {
    v1::ReportFile* m = out->add_files();
    m->set_name(f.name);
    m->set_json_pointer(f.json_pointer);
    m->set_text(f.text);
  }
  for (const auto& t : r.tables) {
    v1::ReportTable* m = out->add_tables();
    m->set_name(t.name);
    m->set_json_pointer(t.json_pointer);
    for (const auto& c : t.comments) m->add_comments(c);
    for (const auto& c : t.columns) {
      v1::ReportColumn* col = m->add_columns();
      col->set_name(c.name);
      col->mutable_values()->Assign(c.values.begin(), c.values.end());
      for (const auto& s : c.text) col->add_text(s);
    }
  }
}

AnalysisReport fromMessage(const v1::AnalysisReport& m) {
  AnalysisReport r;
  r.analysis = m.analysis();
  r.summary = nlohmann::json::parse(m.summary_json());
  r.warnings.assign(m.warnings().begin(), m.warnings().end());
  for (const auto& t : m.tables()) {
    ReportTable table{t.name(), t.json_pointer(), {t.comments().begin(), t.comments().end()}, {}};
    for (const auto& c : t.columns())
      table.columns.push_back({c.name(), {c.values().begin(), c.values().end()}, {c.text().begin(), c.text().end()}});
    r.tables.push_back(std::move(table));
  }
  for (const auto& f : m.files()) r.files.push_back({f.name(), f.json_pointer(), f.text()});
  return r;
}

namespace {

v1::Wear wear(WearState w) {
  switch (w) {
    case WearState::kNew: return v1::WEAR_NEW;
    case WearState::kHalfWorn: return v1::WEAR_HALF_WORN;
    case WearState::kWorn: return v1::WEAR_WORN;
  }
  return v1::WEAR_UNSPECIFIED;
}

v1::OperatingPoint operatingPoint(OperatingPointKind k) {
  switch (k) {
    case OperatingPointKind::kAdhesionLimit: return v1::OPERATING_POINT_ADHESION_LIMIT;
    case OperatingPointKind::kNominalTorque: return v1::OPERATING_POINT_NOMINAL_TORQUE;
    case OperatingPointKind::kCreepageRatio: return v1::OPERATING_POINT_CREEPAGE_RATIO;
    case OperatingPointKind::kSpeed: return v1::OPERATING_POINT_SPEED;
  }
  return v1::OPERATING_POINT_UNSPECIFIED;
}

}  // namespace

v1::AnalysisCase toMessage(const AnalysisCase& c) {
  if (!c.roughness_file.empty())
    throw ValidationError("--roughness", "'" + c.roughness_file + "'",
                          "a roughness file is read locally only (the server uses its embedded table's columns)");
  v1::AnalysisCase m;
  if (!c.parameter_file.empty()) {
    const ParameterTable t = baseParameterTable(c);
    for (const auto& [key, e] : t.entries()) (*m.mutable_overrides())[key] = e.value;
  }
  for (const auto& [k, v] : c.overrides) (*m.mutable_overrides())[k] = v;
  m.set_wear(wear(c.wear));
  if (c.crown_position_m) m.set_crown_position_m(*c.crown_position_m);
  m.set_pads(c.pads == PadPreset::kRigid ? v1::PADS_RIGID : v1::PADS_ELASTIC);
  m.set_track_damping(c.track_damping == TrackDamping::kHysteretic ? v1::TRACK_DAMPING_HYSTERETIC : v1::TRACK_DAMPING_VISCOUS);
  m.set_vertical_undamped(c.vertical_undamped);
  m.set_elastic_modes(c.elastic_modes);
  m.set_roughness_column(c.roughness_column);
  m.set_roughness_level_offset_db(c.roughness_level_offset_db);
  m.set_seed(c.seed);
  m.set_equal_phases(c.equal_phases);
  m.set_line_spacing_hz(c.line_spacing_hz);
  m.set_max_frequency_hz(c.max_frequency_hz);
  m.set_rail_condition(c.rail_condition == RailCondition::kDry ? v1::RAIL_CONDITION_DRY : v1::RAIL_CONDITION_WET);
  if (c.coupling_damping_degree) m.set_coupling_damping_degree(*c.coupling_damping_degree);
  if (c.guidance_damping_degree) m.set_guidance_damping_degree(*c.guidance_damping_degree);
  if (c.guidance_stiffness_n_m) m.set_guidance_stiffness_n_m(*c.guidance_stiffness_n_m);
  m.set_drive_undamped(c.drive_undamped);
  m.set_motor(c.motor == MotorModel::kKloss ? v1::MOTOR_KLOSS : v1::MOTOR_CIRCUIT);
  m.set_stator_resistance_ratio(c.stator_resistance_ratio);
  m.set_operating_point(operatingPoint(c.operating_point));
  if (c.static_friction) m.set_static_friction(*c.static_friction);
  if (c.creepage_ratio) m.set_creepage_ratio(*c.creepage_ratio);
  if (c.speed_m_s) m.set_speed_m_s(*c.speed_m_s);
  m.set_duration_s(c.duration_s);
  m.set_transient_s(c.transient_s);
  m.set_time_step_s(c.time_step_s);
  return m;
}

v1::AnalysisRequest toRequest(const AnalysisCase& c, const AnalysisOptions& options) {
  v1::AnalysisRequest r;
  *r.mutable_case_() = toMessage(c);
  for (const auto& [k, v] : options.values()) (*r.mutable_options())[k] = v;
  return r;
}

}  // namespace wheelset::proto
