#include "wheelset/optimiser/calibration_report.hpp"

// Stages, each its own fit (one residual variance scales all std of a fit, so a group that cannot
// be matched would inflate the std of a group that can):
//   1a bending   axle.bending_diameter to bending_1 / bending_2 (80.3 / 213.1 Hz, wheels and crown
//                only). The other estimates that move the bending modes (wheel and crown rotary
//                inertia ratios, crown mass) change the ratio f2/f1 by a few per cent only
//                (2.07-2.20 for a factor 2-10 on each); the published ratio 2.65 is out of reach,
//                so they are left at their estimates and the residual is reported.
//   1b track     track.pad_stiffness_elastic, track.pad_stiffness_rigid, track.ballast_stiffness,
//                track.sleeper_mass_per_length to the wheelset-on-track peaks (40 / 36 Hz) and the
//                located rail anti-resonances (200 / 150 Hz), with the stage-1a set.
//   2  forced    guidance and coupling damping degrees, wheelset.modal_damping_ratio and
//                roughness_level_offset_db to the published forced-response RMS at the
//                adhesion-limit reference case (traction force, motor torque, friction per wheel;
//                rigid and elastic pads), with the stage-1 set. The published "motor torque" is
//                read as the electromagnetic torque (motor_torque_rms_nm) or as the torque the
//                coupling transmits (coupling_torque_rms_nm), option motor-torque-reading.
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/parameter_writer.hpp"
#include "wheelset/parameters/published.hpp"

namespace wheelset::optimiser {

namespace {

// Relative standard error given to each published figure. The thesis quotes the vertical
// frequencies as "about" (≈ 40 Hz) and the others to 3-4 digits; 2 % is the reading resolution of
// "≈ 40 Hz" and weighs every figure of a group alike (relative, so a 200 Hz target does not
// outweigh a 36 Hz one). Within a fit only the ratios of the sigmas matter for the values; the
// reported std are scaled by the residual variance.
constexpr double kFrequencySigmaRel = 0.02;
// The forced-response RMS figures, read from the thesis's tables (3-4 digits): the same 2 % on a
// log scale, each output and pads preset alike.
constexpr double kForcedSigmaRel = 0.02;
// Which free parameters the forced-response data determine (stage 2 is screened, then refitted
// with those only, so that the file carries no value the data do not fix). Determined: the rank
// test passed (identifiable), not on a bound, and a one-std band narrower than the value itself
// (a positive parameter whose band reaches zero or its double is not an estimate), or, for the
// roughness offset (dB, linear), narrower than 3 dB (a factor 1.4 on every RMS).
constexpr double kMaxDeterminedRelativeStd = 1.0;
constexpr double kMaxDeterminedOffsetStdDb = 3.0;
// Ceres' projected line search may stop on its parameter tolerance when a parameter reaches a
// bound; a fit is restarted from its result while that lowers the cost by more than this
// (relative), at most kMaxRestarts times.
constexpr double kRestartCostDecrease = 1e-6;
constexpr int kMaxRestarts = 3;

// The two readings of the thesis's "motor torque" and the case output each one fits.
struct MotorTorqueReading {
  const char* name;
  const char* output;
  const char* note;
};
constexpr MotorTorqueReading kReadings[] = {
    {"electromagnetic", "motor_torque_rms_nm",
     "motor torque: the thesis does not say whether it is the electromagnetic torque or the torque the coupling "
     "transmits; fitted here as the electromagnetic torque i*C_m at the wheelset (motor_torque_rms_nm); "
     "--motor-torque-reading coupling fits coupling_torque_rms_nm instead"},
    {"coupling", "coupling_torque_rms_nm",
     "motor torque: the thesis does not say whether it is the electromagnetic torque or the torque the coupling "
     "transmits; fitted here as the coupling torque i*T_a at the wheelset (coupling_torque_rms_nm); "
     "--motor-torque-reading electromagnetic fits motor_torque_rms_nm instead"},
};
// kDefaultMotorTorqueReading, the reading that fits the published forced RMS better, from both
// runs of `wheelset calibrate`: coupling (stage-2 cost 59.1 against 82.1; the torque rows +2.5 /
// -1.6 % against -5.9 / -9.3 %, rigid / elastic pads; largest deviation 15.8 % against 20.7 %,
// friction wheel 2 with elastic pads).

const MotorTorqueReading& parseReading(const AnalysisOptions& o) {
  const std::string s = o.text("motor-torque-reading", kDefaultMotorTorqueReading);
  for (const MotorTorqueReading& r : kReadings)
    if (s == r.name) return r;
  throw ValidationError(o.field("motor-torque-reading"), "'" + s + "'",
                        o.field("motor-torque-reading") + " is electromagnetic or coupling");
}

struct Stage {
  std::string name;
  std::string description;
  Measurement measurement;
  std::vector<FreeParameter> free;
  bool screen = false;  // refit with the determined parameters only
  IdentificationResult result;
  std::optional<IdentificationResult> screening;  // the fit of every free parameter
  std::vector<Complex> before;       // at the embedded reference set
  std::vector<Complex> stage_start;  // at the stage's start (the previous stage's set)
};

std::string frequencyCsv(const std::vector<std::pair<std::string, double>>& targets, const std::string& what) {
  std::ostringstream s;
  s << "# " << what << "\nquantity,value_hz,sigma_hz\n";
  for (const auto& [q, v] : targets) s << q << ',' << formatValue(v) << ',' << formatValue(kFrequencySigmaRel * v) << '\n';
  return s.str();
}

std::string forcedCsv(const MotorTorqueReading& reading) {
  const char* kOutputs[published::kForcedRmsCount] = {"traction_force_rms_n", reading.output, "friction_wheel1_rms_n",
                                                      "friction_wheel2_rms_n"};
  std::ostringstream s;
  s << "# published forced response at the adhesion limit, damping degrees 0.1 (MODEL.md 6)\n"
       "output,pads,value,sigma_rel\n";
  for (const char* pads : {"rigid", "elastic"})
    for (int i = 0; i < published::kForcedRmsCount; ++i) {
      const double v = std::string(pads) == "rigid" ? published::kForcedRmsRigidPads[i] : published::kForcedRmsElasticPads[i];
      s << kOutputs[i] << ',' << pads << ',' << formatValue(v) << ',' << formatValue(kForcedSigmaRel) << '\n';
    }
  return s.str();
}

std::vector<Stage> stages(bool with_forced, const MotorTorqueReading& reading) {
  std::vector<Stage> out;
  out.push_back({"1a-bending", "bending frequencies, wheels and crown only (new wheels)",
                 parseMeasurement(frequencyCsv({{"bending_1", published::kBendingSymmetricHz},
                                                {"bending_2", published::kBendingAntisymmetricHz}},
                                               "published bending frequencies, new wheels (MODEL.md 6)"),
                                  "frequencies", "published:bending"),
                 {{"axle.bending_diameter", {}, {}, {}}},
                 false,
                 {},
                 {},
                 {},
                 {}});
  out.push_back({"1b-track", "wheelset on the track and rail anti-resonance, both pad presets",
                 parseMeasurement(frequencyCsv({{"wheelset_on_track_rigid", published::kRigidOnTrackRigidPadsHz},
                                                {"wheelset_on_track_elastic", published::kRigidOnTrackElasticPadsHz},
                                                {"rail_antiresonance_rigid", published::kRailAntiResonanceRigidPadsHz},
                                                {"rail_antiresonance_elastic", published::kRailAntiResonanceElasticPadsHz}},
                                               "published vertical characteristic frequencies (MODEL.md 6)"),
                                  "frequencies", "published:track"),
                 {{"track.pad_stiffness_elastic", {}, {}, {}},
                  {"track.pad_stiffness_rigid", {}, {}, {}},
                  {"track.ballast_stiffness", {}, {}, {}},
                  {"track.sleeper_mass_per_length", {}, {}, {}}},
                 false,
                 {},
                 {},
                 {},
                 {}});
  if (with_forced)
    out.push_back({"2-forced", "forced-response RMS at the adhesion-limit reference case, both pad presets",
                   parseMeasurement(forcedCsv(reading), "outputs", "published:forced"),
                   {{"guidance_damping_degree", {}, {}, {}},
                    {"coupling_damping_degree", {}, {}, {}},
                    {"wheelset.modal_damping_ratio", {}, {}, {}},
                    {"roughness_level_offset_db", {}, {}, {}}},
                   true,
                   {},
                   {},
                   {},
                   {}});
  return out;
}

// One row of the combined residual table.
struct TableRow {
  std::string stage, quantity, unit;
  double measured = 0, before = 0, start = 0, after = 0, deviation_percent = 0, residual = 0;
  std::string note;
};

std::vector<TableRow> table(const std::vector<Stage>& all, const MotorTorqueReading& reading) {
  std::vector<TableRow> rows;
  for (const Stage& s : all) {
    const bool forced = s.measurement.spec.kind == MeasurementKind::kCaseOutputs;
    for (std::size_t i = 0; i < s.result.residuals.size(); ++i) {
      const ResidualRow& r = s.result.residuals[i];
      TableRow t;
      t.stage = s.name;
      t.quantity = r.quantity;
      t.unit = forced ? info(parseCaseOutput(s.measurement.outputs[i].output)).unit : "Hz";
      t.measured = r.measured;
      t.before = s.before.at(i).real();
      t.start = s.stage_start.at(i).real();
      t.after = r.model;
      t.deviation_percent = 100.0 * (r.model - r.measured) / r.measured;
      t.residual = r.residual;
      if (forced && s.measurement.outputs[i].output == reading.output) t.note = reading.note;
      rows.push_back(t);
    }
  }
  return rows;
}

bool determined(const IdentifiedParameter& p) {
  if (!p.identifiable || p.at_bound || !std::isfinite(p.std_dev)) return false;
  if (p.name == "roughness_level_offset_db") return p.std_dev < kMaxDeterminedOffsetStdDb;
  return p.std_dev < kMaxDeterminedRelativeStd * std::abs(p.value);
}

// identify(), restarted from its result while that lowers the cost (see kMaxRestarts); the
// parameters keep the first start.
IdentificationResult fitWithRestarts(const AnalysisCase& start, const Measurement& m,
                                                const std::vector<FreeParameter>& free,
                                                const IdentificationOptions& o) {
  IdentificationResult r = identify(start, {m}, free, o);
  for (int k = 0; k < kMaxRestarts && r.status == FitStatus::kConverged; ++k) {
    // The same bounds and scales as the first fit (the defaults would follow the new start).
    std::vector<FreeParameter> same = free;
    for (std::size_t i = 0; i < same.size(); ++i) {
      same[i].lower = r.parameters[i].lower;
      same[i].upper = r.parameters[i].upper;
      same[i].log_scale = r.parameters[i].log_scale;
    }
    IdentificationResult again = identify(r.fitted_case, {m}, same, o);
    const bool better = again.status == FitStatus::kConverged && again.cost < r.cost * (1 - kRestartCostDecrease);
    if (!better) break;
    for (std::size_t i = 0; i < again.parameters.size(); ++i) again.parameters[i].start = r.parameters[i].start;
    again.initial_cost = r.initial_cost;
    again.iterations += r.iterations;
    again.evaluations += r.evaluations;
    again.seconds += r.seconds;
    r = std::move(again);
  }
  return r;
}

ReportTable residualTable(const std::vector<TableRow>& rows) {
  ReportTable t{kCalibratedResidualTable, "/residual_table", {}, {}};
  const char* headers[] = {"stage",           "quantity",          "unit",              "measured", "model_reference",
                           "model_stage_start", "model_calibrated", "deviation_percent", "residual", "note"};
  for (const char* h : headers) t.columns.push_back({h, {}, {}});
  for (const TableRow& r : rows) {
    const std::string cells[] = {r.stage,
                                 r.quantity,
                                 r.unit,
                                 formatValue(r.measured),
                                 formatValue(r.before),
                                 formatValue(r.start),
                                 formatValue(r.after),
                                 formatValue(r.deviation_percent),
                                 formatValue(r.residual),
                                 r.note};
    for (std::size_t c = 0; c < t.columns.size(); ++c) t.columns[c].text.push_back(cells[c]);
  }
  return t;
}

}  // namespace

const std::set<std::string>& calibrateOptionNames() {
  static const std::set<std::string> names = {"stage", "motor-torque-reading"};
  return names;
}

namespace {
std::string parseStage(const AnalysisOptions& o) {
  o.requireKnown(calibrateOptionNames());
  const std::string stage = o.text("stage", "all");
  if (stage != "1" && stage != "all") throw ValidationError(o.field("stage"), "'" + stage + "'", o.field("stage") + " is 1 or all");
  return stage;
}
}  // namespace

void validateCalibration(const AnalysisOptions& o) {
  (void)parseStage(o);
  (void)parseReading(o);
}

AnalysisReport calibrationReport(const AnalysisOptions& o, int threads, const FitMonitor& monitor) {
  const std::string stage_option = parseStage(o);
  const MotorTorqueReading& reading = parseReading(o);
  IdentificationOptions fit;
  fit.threads = threads;
  fit.validate();

  std::vector<Stage> all = stages(stage_option == "all", reading);
  const AnalysisCase reference;  // the embedded reference set, adhesion-limit reference case
  AnalysisCase current = reference;
  std::map<std::string, std::string> sources;
  bool ok = true, cancelled = false;
  for (Stage& s : all) {
    s.before = predict(reference, s.measurement);
    s.stage_start = predict(current, s.measurement);
    const std::string label = "stage " + s.name;
    if (monitor) fit.progress = [&monitor, label](const FitProgress& p) { return monitor(label, p); };
    s.result = fitWithRestarts(current, s.measurement, s.free, fit);
    if (s.screen && s.result.status == FitStatus::kConverged) {
      std::vector<FreeParameter> kept;
      for (std::size_t i = 0; i < s.free.size(); ++i)
        if (determined(s.result.parameters[i])) kept.push_back(s.free[i]);
      if (!kept.empty() && kept.size() < s.free.size()) {
        s.screening = std::move(s.result);
        s.result = fitWithRestarts(current, s.measurement, kept, fit);
      }
    }
    cancelled = s.result.status == FitStatus::kCancelled;
    ok = usable(s.result.status) && s.result.residuals.size() == s.measurement.residualCount();
    if (!ok) break;
    current = s.result.fitted_case;
    for (const auto& [key, src] : s.result.fitted_sources) sources[key] = src;
  }

  // The calibrated set: the last fitted case's table, with every case-field result that stands for
  // a key (the damping degrees) written to that key.
  ParameterTable calibrated = parameterTable(current);
  for (const char* field : {"coupling_damping_degree", "guidance_damping_degree"}) {
    const std::string key = std::string("drive.") + field;
    if (sources.count(key)) calibrated = calibrated.with(key, current.get(field));
  }
  const std::vector<TableRow> rows = ok ? table(all, reading) : std::vector<TableRow>{};
  const TableRow* worst = nullptr;
  for (const TableRow& r : rows)
    if (!worst || std::abs(r.deviation_percent) > std::abs(worst->deviation_percent)) worst = &r;

  const std::string command = "wheelset calibrate --out-dir DIR" +
                              std::string(stage_option == "all" ? "" : " --stage " + stage_option) +
                              (std::string(reading.name) == kDefaultMotorTorqueReading
                                   ? ""
                                   : " --motor-torque-reading " + std::string(reading.name));
  AnalysisReport report;
  report.analysis = kCalibrateAnalysis;
  if (ok) {
    std::vector<std::string> comments = {
        "Calibrated parameter set: the reference set (lema_reference.csv) with its estimates fitted to the",
        "thesis's published figures (MODEL.md 6) by `" + command + "`; reproducible by that command.",
        "Provenance 'fit' marks the fitted keys. Stages (each its own least-squares fit, 2 % relative sigma):"};
    for (const Stage& s : all) {
      if (s.screening) {
        std::string screened = "  " + s.name + " screening (every free parameter; determined =";
        for (const auto& p : s.screening->parameters) screened += " " + p.name + (determined(p) ? " yes" : " no");
        comments.push_back(screened + "):");
        for (const auto& p : s.screening->parameters)
          comments.push_back("    " + p.name + " = " + formatValue(p.value) + " +- " + formatValue(p.std_dev) +
                             (p.at_bound ? " (at a bound)" : ""));
      }
      comments.push_back("  " + s.name + ": " + s.description + " (" + std::string(toString(s.result.status)) + ")");
      for (const auto& p : s.result.parameters)
        comments.push_back("    " + p.name + " = " + formatValue(p.value) + " +- " + formatValue(p.std_dev) +
                           (p.identifiable ? "" : " (not identifiable: kept at its start)") +
                           (p.name == "roughness_level_offset_db" ? " (a case field, not a key of this file)" : ""));
    }
    if (worst)
      comments.push_back("Largest deviation from a published figure: " + worst->stage + " " + worst->quantity + " " +
                         formatFixed(worst->deviation_percent, 1) + " %.");
    report.files.push_back({kCalibratedParameterFile, "/parameters_file", formatParameterFile(calibrated, comments, sources)});
    report.tables.push_back(residualTable(rows));
  }

  nlohmann::json st = nlohmann::json::array();
  for (const Stage& s : all) {
    nlohmann::json j = identificationJson(s.result);
    j["name"] = s.name;
    j["description"] = s.description;
    if (s.screening) {
      j["screening"] = identificationJson(*s.screening);
      nlohmann::json d = nlohmann::json::object();
      for (const auto& p : s.screening->parameters) d[p.name] = determined(p);
      j["determined"] = d;
    }
    st.push_back(j);
  }
  nlohmann::json res = nlohmann::json::array();
  for (const TableRow& r : rows)
    res.push_back({{"stage", r.stage}, {"quantity", r.quantity}, {"unit", r.unit}, {"measured", r.measured},
                   {"model_reference", r.before}, {"model_stage_start", r.start}, {"model_calibrated", r.after},
                   {"deviation_percent", r.deviation_percent}, {"residual", r.residual}, {"note", r.note}});
  report.summary = {{"status", ok ? "converged" : cancelled ? "cancelled" : "failed"},
                    {"stage", stage_option},
                    {"command", command},
                    {"stages", st},
                    {"residuals", res},
                    {"roughness_level_offset_db", current.roughness_level_offset_db},
                    {"motor_torque_reading", reading.name},
                    {"motor_torque_note", reading.note},
                    {"parameters_file", nullptr},
                    {"residual_table", nullptr}};
  report.summary["largest_deviation"] = worst ? nlohmann::json{{"stage", worst->stage},
                                                               {"quantity", worst->quantity},
                                                               {"deviation_percent", worst->deviation_percent}}
                                              : nlohmann::json(nullptr);
  return report;
}

}  // namespace wheelset::optimiser
