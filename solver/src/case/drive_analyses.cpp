// The drive's analyses at a case's operating point: creep curve, stationary regimes, linear
// stability, the forced response (linearised, or also in the time domain) and the free motion.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "analyses_internal.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/case/result_json.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/published.hpp"

namespace wheelset::analyses {

namespace {

// Amplitude columns of the drive outputs against frequency.
ReportTable driveSpectrumTable(const std::string& name, const std::string& method) {
  ReportTable t{name, "", {method}, {{"frequency_hz", {}, {}}}};
  for (int k = 0; k < kDriveOutputs; ++k)
    t.columns.push_back({std::string(kDriveOutputNames[k]) + "_amplitude_" + kDriveOutputUnits[k], {}, {}});
  return t;
}

}  // namespace

AnalysisReport creep(const AnalysisCase& c, const AnalysisOptions&) {
  const OperatingPointResult op = caseOperatingPoint(c, parameterTable(c));
  const DriveModel& m = op.model;
  const std::string condition(toString(c.rail_condition));
  ReportTable table{"creep_curve_" + condition, "/csv",
                    {"Polach creep force at Q0 = " + formatValue(m.staticLoad()) + " N, V = " + formatValue(m.speed()) +
                     " m/s, mu_0 = " + formatValue(m.creep().parameters().max_friction)},
                    {{"creepage", {}, {}}, {"slip_velocity_m_s", {}, {}}, {"friction_coefficient", {}, {}}, {"force_n", {}, {}}}};
  for (int k = 0; k <= 400; ++k) {
    const double s = 1e-5 * std::pow(1e4, k / 400.0);  // 1e-5 .. 0.1
    table.columns[0].values.push_back(s);
    table.columns[1].values.push_back(s * m.speed());
    table.columns[2].values.push_back(m.creep().friction(s * m.speed()));
    table.columns[3].values.push_back(m.creep().force(s, m.speed(), m.staticLoad()));
  }
  const auto adh = m.creep().adhesionLimit(m.speed(), m.staticLoad());
  AnalysisReport r;
  r.tables.push_back(std::move(table));
  r.summary = {{"case", c.toJson()},
               {"condition", condition},
               {"speed_m_s", m.speed()},
               {"kalker_c11", m.creep().contact().c11},
               {"kalker_slope_n", m.creep().kalkerSlope(m.staticLoad())},
               {"adhesion_limit_found", adh.found},
               {"adhesion_creepage", adh.creepage},
               {"adhesion_force_n", adh.force_n},
               {"adhesion_coefficient", adh.force_n / m.staticLoad()}};
  return r;
}

AnalysisReport stationary(const AnalysisCase& c, const AnalysisOptions&) {
  const ParameterTable t = parameterTable(c);
  const OperatingPointResult op = caseOperatingPoint(c, t);
  const DriveModel& m = op.model;
  AnalysisReport r;
  nlohmann::json& j = r.summary;
  j = {{"case", c.toJson()}, {"model", m.description()}};
  j["regimes"] = nlohmann::json::array();
  for (const auto& g : stationaryRegimes(m)) j["regimes"].push_back(regimeJson(g));
  const auto adh = m.creep().adhesionLimit(m.speed(), m.staticLoad());
  j["adhesion_limit"] = {{"found", adh.found}, {"creepage", adh.creepage}, {"force_n", adh.force_n},
                         {"wheelset_torque_nm", 2 * m.wheelRadius() * adh.force_n}};
  j["at_nominal_torque"] = nlohmann::json::array();
  for (const auto& g : regimesAtTorque(m, published::kNominalWheelsetTorqueNm)) j["at_nominal_torque"].push_back(regimeJson(g));
  // Speed at which the motor develops its nominal torque, against mu_s, dry and wet.
  ReportTable table{"nominal_torque_speed", "/nominal_torque_speed_csv", {},
                    {{"condition", {}, {}}, {"mu_s", {}, {}}, {"achievable", {}, {}}, {"speed_m_s", {}, {}},
                     {"speed_kmh", {}, {}}, {"creepage", {}, {}}, {"efficiency", {}, {}}, {"adhesion_torque_nm", {}, {}}}};
  for (RailCondition rc : {RailCondition::kDry, RailCondition::kWet})
    for (int k = 0; k <= 30; ++k) {
      const double mu = 0.25 + 0.01 * k;
      DriveModel mm(m.wheelset(), m.drive(), m.motor().parameters(), PolachParameters::fromTable(t, rc).withStaticFriction(mu),
                    ContactParameters::fromTable(t));
      if (m.usesEquivalentCircuit()) mm = mm.withMotorCircuit(*m.motorCircuit());
      const NominalTorquePoint n = nominalTorqueSpeed(mm);
      table.columns[0].text.push_back(std::string(toString(rc)));
      const double row[] = {mu, n.achievable ? 1.0 : 0.0, n.speed_m_s, n.speed_m_s * 3.6, n.creepage, n.efficiency,
                            n.adhesion_torque_nm};
      for (std::size_t col = 0; col < std::size(row); ++col) table.columns[col + 1].values.push_back(row[col]);
    }
  r.tables.push_back(std::move(table));
  return r;
}

AnalysisReport stability(const AnalysisCase& c, const AnalysisOptions&) {
  const OperatingPointResult op = caseOperatingPoint(c, parameterTable(c));
  const DriveModel& m = op.model;
  AnalysisReport r;
  r.summary = {{"case", c.toJson()}, {"model", m.description()}};
  r.summary["regimes"] = nlohmann::json::array();
  for (const auto& g : stationaryRegimes(m))
    r.summary["regimes"].push_back({{"regime", regimeJson(g)}, {"stability", stabilityJson(linearStability(m, g))}});
  return r;
}

AnalysisReport forced(const AnalysisCase& c, const AnalysisOptions& o) {
  const std::string method = o.text("method", "both");
  if (method != "time" && method != "linear" && method != "both")
    throw ValidationError(o.field("method"), "'" + method + "'", o.field("method") + " is time, linear or both");
  const bool harmonics = o.onOff("harmonics", false);
  std::vector<CaseOutput> outputs = {CaseOutput::kContactForceWheel1Rms, CaseOutput::kContactForceWheel2Rms};
  if (method != "time")
    outputs.insert(outputs.end(), {CaseOutput::kTractionForceRms, CaseOutput::kMotorTorqueRms,
                                   CaseOutput::kFrictionWheel1Rms, CaseOutput::kFrictionWheel2Rms,
                                   CaseOutput::kCouplingTorqueRms});
  if (method != "linear")
    outputs.insert(outputs.end(), {CaseOutput::kTractionForceRmsTime, CaseOutput::kMotorTorqueRmsTime,
                                   CaseOutput::kFrictionWheel1RmsTime, CaseOutput::kFrictionWheel2RmsTime,
                                   CaseOutput::kCouplingTorqueRmsTime});
  CaseEvaluator evaluator(/*keep_spectra=*/true, /*torque_harmonics=*/harmonics);
  const CaseEvaluation e = evaluator.evaluate(c, outputs);
  AnalysisReport r;
  const std::string stem(toString(c.pads));
  // The evaluator's (linearised about an unstable regime), named by pad preset as the contact
  // loss's warning is: a command may report both presets.
  for (const std::string& w : e.warnings) r.warnings.push_back(stem + " pads: " + w);
  nlohmann::json& p = r.summary;
  p = {{"case", c.toJson()},
       {"model", e.model},
       {"static_friction", e.static_friction},
       {"speed_m_s", e.speed_m_s},
       {"speed_kmh", e.speed_m_s * 3.6},
       {"regime", regimeJson(e.regime)},
       {"outputs", e.values},
       {"contact_force_rms_n", {e.values.at("contact_force_wheel1_rms_n"), e.values.at("contact_force_wheel2_rms_n")}}};
  if (e.linear) {
    ReportTable t = driveSpectrumTable("drive_spectra_linear_" + stem, e.linear->method);
    t.json_pointer = "/linear/csv";
    for (std::size_t n = 0; n < e.linear->frequency_hz.size(); ++n) {
      t.columns[0].values.push_back(e.linear->frequency_hz[n]);
      for (int k = 0; k < kDriveOutputs; ++k) t.columns[k + 1].values.push_back(std::abs(e.linear->lines[k][n]));
    }
    r.tables.push_back(std::move(t));
    // The regime linearised about: unstable, the linear response describes no steady state
    // (the evaluator's warning, below).
    p["linear"] = {{"method", e.linear->method},
                   {"stability_margin_per_s", e.linear->regime_max_real_part},
                   {"describes_steady_state", linearOutputsDescribeSteadyState(e.linear->regime_max_real_part)}};
    for (int k = 0; k < kDriveOutputs; ++k) p["linear"]["rms"][kDriveOutputNames[k]] = e.linear->rms[k];
    if (e.harmonics) {
      // The harmonic lines apart from the load lines' table: their amplitudes per output, and the
      // loads' RMS alone (rms^2 = loads_rms^2 + 1/2 sum_k amplitude_k^2).
      nlohmann::json lines = nlohmann::json::array();
      for (const TorqueHarmonicLine& l : e.linear->harmonics) {
        nlohmann::json line = {{"order", l.order}, {"frequency_hz", l.frequency_hz}, {"torque_amplitude_nm", l.torque_amplitude_nm}};
        for (int k = 0; k < kDriveOutputs; ++k) line["amplitude"][kDriveOutputNames[k]] = std::abs(l.response[k]);
        lines.push_back(std::move(line));
      }
      p["linear"]["harmonics"] = std::move(lines);
      for (int k = 0; k < kDriveOutputs; ++k) p["linear"]["loads_rms"][kDriveOutputNames[k]] = e.linear->loads_rms[k];
    }
  }
  if (e.harmonics)
    p["harmonics"] = {{"supply_frequency_hz", e.supply_frequency_hz},
                      {"order6_amplitude", e.harmonics->order6_amplitude},
                      {"order12_amplitude", e.harmonics->order12_amplitude},
                      {"torque", "C_m [1 + a6 cos(2 pi 6 f1 t) + a12 cos(2 pi 12 f1 t)] on the fixed supply f1"}};
  if (e.time) {
    const ForcedResponse& tr = *e.time;
    ReportTable t = driveSpectrumTable("drive_spectra_time_" + stem, tr.method);
    t.json_pointer = "/time/csv";
    const auto& s0 = tr.channels[0].spectrum;
    for (std::size_t k = 1; k < s0.frequency_hz.size() && s0.frequency_hz[k] <= c.max_frequency_hz; ++k) {
      t.columns[0].values.push_back(s0.frequency_hz[k]);
      for (int ch = 0; ch < kDriveOutputs; ++ch) t.columns[ch + 1].values.push_back(tr.channels[ch].spectrum.amplitude[k]);
    }
    r.tables.push_back(std::move(t));
    // The first seconds of the record as time histories (the whole record is 26 s at 4 kHz).
    const double history_s = o.number("history", kForcedHistory_s);
    require(history_s >= 0, o.field("history"), history_s, o.field("history") + " >= 0 (seconds of the record)");
    const std::size_t rows = std::min(tr.channels[0].series.size(),
                                      static_cast<std::size_t>(std::floor(history_s * tr.sample_rate_hz + 0.5)));
    if (rows > 0) {
      ReportTable h{"drive_history_" + stem, "/time/history_csv",
                    {tr.method, "the first " + formatValue(history_s) + " s of the record (after the transient)"},
                    {{"time_s", {}, {}}}};
      for (int k = 0; k < kDriveOutputs; ++k)
        h.columns.push_back({std::string(kDriveOutputNames[k]) + "_" + kDriveOutputUnits[k],
                             {tr.channels[k].series.begin(), tr.channels[k].series.begin() + static_cast<std::ptrdiff_t>(rows)},
                             {}});
      for (std::size_t i = 0; i < rows; ++i) h.columns[0].values.push_back(static_cast<double>(i) / tr.sample_rate_hz);
      r.tables.push_back(std::move(h));
    }
    p["time"] = {{"method", tr.method},
                 {"loss_of_contact_fraction", {tr.contact_loss[0].fraction, tr.contact_loss[1].fraction}},
                 {"min_wheel_load_n", {tr.contact_loss[0].min_load_n, tr.contact_loss[1].min_load_n}}};
    warnContactLoss(r, stem + " pads, time domain", tr.contact_loss[0].fraction, tr.contact_loss[1].fraction);
    for (int k = 0; k < kDriveOutputs; ++k) {
      p["time"]["rms"][kDriveOutputNames[k]] = tr.channels[k].rms;
      p["time"]["mean"][kDriveOutputNames[k]] = tr.channels[k].mean;
    }
  }
  // The published RMS belong to the thesis's case: the adhesion limit, damping degrees 0.1.
  if (c.operating_point == OperatingPointKind::kAdhesionLimit && !c.static_friction) {
    const double* pub = c.pads == PadPreset::kRigid ? published::kForcedRmsRigidPads : published::kForcedRmsElasticPads;
    for (std::size_t k = 0; k < std::size(published::kForcedRmsRigidPads); ++k)
      p["published_rms"][kDriveOutputNames[k]] = pub[k];
  }
  return r;
}

AnalysisReport freeMotion(const AnalysisCase& c, const AnalysisOptions& o) {
  FreeMotionOptions fm;
  fm.duration_s = o.number("duration", fm.duration_s);
  fm.perturbation = o.number("perturbation", fm.perturbation);
  requirePositive(o.field("duration"), fm.duration_s);
  // The limit-cycle detection reads the last windows of a record of at least 1200 samples.
  const double min_duration_s = 1200 / fm.output_rate_hz;
  require(fm.duration_s >= min_duration_s, o.field("duration"), fm.duration_s,
          o.field("duration") + " >= " + formatValue(min_duration_s) + " s (the limit-cycle windows)");
  const OperatingPointResult op = caseOperatingPoint(c, parameterTable(c));
  const FreeMotionResult f = wheelset::freeMotion(op.model, op.regime, fm);
  ReportTable table{"free_motion", "/csv", {f.integrator},
                    {{"time_s", f.time_s, {}}, {"rebound_m", f.rebound_m, {}}, {"wheel_twist_rad", f.twist_rad, {}},
                     {"traction_force_n", f.traction_n, {}}}};
  AnalysisReport r;
  r.tables.push_back(std::move(table));
  r.summary = {{"case", c.toJson()},
               {"model", op.model.description()},
               {"regime", regimeJson(op.regime)},
               {"integrator", f.integrator},
               {"steps_accepted", f.stats.accepted},
               {"steps_rejected", f.stats.rejected},
               {"limit_cycle", limitCycleJson(f.cycle)}};
  return r;
}

}  // namespace wheelset::analyses
