#include "wheelset/case/case_models.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "wheelset/parameters/parameter_file.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/vertical/track_damping_keys.hpp"

namespace wheelset {

ParameterTable baseParameterTable(const AnalysisCase& c) {
  if (c.parameter_file.empty()) return ParameterTable::reference();
  ParameterTable t = ParameterTable::load(c.parameter_file);
  validateParameterFile(t);  // a misspelt or unknown key is an error, not ignored
  return t;
}

ParameterTable parameterTable(const AnalysisCase& c) {
  ParameterTable t = baseParameterTable(c);
  for (const auto& [key, value] : c.overrides) {
    if (findViscousTrackDampingKey(key)) {  // optional: added when the set lacks it
      t = withViscousDamping(t, key, value);
      continue;
    }
    require(t.contains(key), "case.overrides." + key, value, "a key of the parameter set " + t.origin());
    t = t.with(key, value);
  }
  return t;
}

WheelsetParameters caseWheelset(const AnalysisCase& c, const ParameterTable& t) {
  WheelsetParameters w = WheelsetParameters::fromTable(t);
  w.wear = c.wear;
  if (c.crown_position_m) w.crown_position_m = *c.crown_position_m;
  if (c.drive_undamped) w.modal_damping_ratio = 0.0;
  w.validate();
  return w;
}

void validateCaseParameters(const AnalysisCase& c) {
  const ParameterTable t = parameterTable(c);
  (void)caseWheelset(c, t);
  (void)DriveParameters::fromTable(t);
  (void)MotorParameters::fromTable(t);
  (void)PolachParameters::fromTable(t, c.rail_condition);
  (void)ContactParameters::fromTable(t);
  (void)SuspensionParameters::fromTable(t);
  (void)TrackParameters::fromTable(t, c.pads, c.track_damping);
}

SupplyMotor caseSupplyMotor(const AnalysisCase& c, const ParameterTable& t) {
  return SupplyMotor(KlossMotor(MotorParameters::fromTable(t)), SupplyParameters::fromTable(t, c.stator_resistance_ratio));
}

DriveModel caseDriveBase(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w) {
  DriveParameters d = DriveParameters::fromTable(t);
  d.coupling_damping_degree = c.coupling_damping_degree.value_or(d.coupling_damping_degree);
  d.guidance_damping_degree = c.guidance_damping_degree.value_or(d.guidance_damping_degree);
  d.guidance_stiffness_n_m = c.guidance_stiffness_n_m.value_or(d.guidance_stiffness_n_m);
  if (c.drive_undamped) d.coupling_damping_degree = d.guidance_damping_degree = 0.0;
  PolachParameters p = PolachParameters::fromTable(t, c.rail_condition);
  if (c.static_friction) p = p.withStaticFriction(*c.static_friction);
  DriveModel m(w, d, MotorParameters::fromTable(t), p, ContactParameters::fromTable(t));
  if (c.motor == MotorModel::kCircuit) {
    // The circuit that reproduces the Kloss data with R1 = 0, plus R1 = ratio X, at the nominal
    // supply (supply_motor.hpp). The torque depends on R1 / X only (R2 and X scale with U^2 / p).
    const SupplyMotor supply = caseSupplyMotor(c, t);
    m = m.withMotorCircuit(supply.atFrequency(supply.nominalSupplyFrequency()));
    // The circuit must carry the nominal torque (the model checks it when it first needs the
    // nominal speed): said here of the case's field, which sets R1.
    try {
      (void)m.nominalRotorSpeed();
    } catch (const ValidationError& e) {
      if (e.field() != "motor.circuit") throw;
      throw ValidationError("case.stator_resistance_ratio", formatValue(c.stator_resistance_ratio),
                            e.rule() + " (R1 = case.stator_resistance_ratio x X)", e.kind());
    }
  }
  return m;
}

namespace {

// The balanced regime nearest a target creepage.
StationaryRegime regimeNearest(const DriveModel& m, double target, const char* field, double value) {
  const auto regimes = stationaryRegimes(m);
  requireInDomain(!regimes.empty(), field, value, "a stationary regime exists at this operating point");
  const StationaryRegime* best = &regimes.front();
  for (const auto& g : regimes)
    if (std::abs(g.creepage - target) < std::abs(best->creepage - target)) best = &g;
  return *best;
}

DriveModel atSpeed(const DriveModel& m, double v) {
  DriveParameters d = m.drive();
  d.speed_m_s = v;
  return m.withDrive(d);
}

// The nominal-torque regimes' default static friction (the thesis's stable-branch cases).
constexpr double kNominalTorqueDefaultMu = 0.55;

// The operating point as the case defines it (resolveOperatingPoint names its errors).
OperatingPointResult resolveGivenOperatingPoint(const AnalysisCase& c, const DriveModel& base) {
  switch (c.operating_point) {
    case OperatingPointKind::kAdhesionLimit: {
      const double mu = c.static_friction ? *c.static_friction : staticFrictionForNominalAdhesionLimit(base);
      const DriveModel at_mu = c.static_friction ? base : base.withStaticFriction(mu);
      const DriveModel m = atSpeed(at_mu, speedAtCreepageRatio(at_mu, 1.0));
      const double s_adh = m.creep().requireAdhesionLimit(m.speed(), m.staticLoad()).creepage;
      return OperatingPointResult{mu, m.speed(), m, regimeNearest(m, s_adh, "case.operating_point", 1.0)};
    }
    case OperatingPointKind::kNominalTorque: {
      const double mu = c.static_friction.value_or(kNominalTorqueDefaultMu);
      const DriveModel at_mu = base.withStaticFriction(mu);
      const NominalTorquePoint p = nominalTorqueSpeed(at_mu);
      requireInDomain(p.achievable, "case.static_friction", mu,
              "the adhesion limit carries the nominal torque at this static friction (nominal-torque point)");
      const DriveModel m = atSpeed(at_mu, p.speed_m_s);
      return OperatingPointResult{mu, m.speed(), m, regimeNearest(m, p.creepage, "case.static_friction", mu)};
    }
    case OperatingPointKind::kCreepageRatio: {
      const double kappa = *c.creepage_ratio;
      const DriveModel m = atSpeed(base, speedAtCreepageRatio(base, kappa));
      const double s_adh = m.creep().requireAdhesionLimit(m.speed(), m.staticLoad()).creepage;
      return OperatingPointResult{m.creep().parameters().max_friction, m.speed(), m,
                                  regimeNearest(m, kappa * s_adh, "case.creepage_ratio", kappa)};
    }
    case OperatingPointKind::kSpeed: {
      const DriveModel m = atSpeed(base, *c.speed_m_s);
      return OperatingPointResult{m.creep().parameters().max_friction, m.speed(), m,
                                  regimeNearest(m, 0.0, "case.speed_m_s", *c.speed_m_s)};
    }
  }
  throw ValidationError("case.operating_point", "?", "a known operating point");
}

}  // namespace

OperatingPointResult resolveOperatingPoint(const AnalysisCase& c, const DriveModel& base) {
  try {
    return resolveGivenOperatingPoint(c, base);
  } catch (const ValidationError& e) {
    // The drive names its own inputs (drive.speed, creepage_ratio) where it finds the point
    // outside its domain: name the case's field that placed the point there instead.
    if (!e.outsideDomain()) throw;
    if (e.field() == "drive.speed" && c.operating_point == OperatingPointKind::kSpeed) throw e.renamed("case.speed_m_s");
    if (e.field() == "creepage_ratio" && c.operating_point == OperatingPointKind::kCreepageRatio)
      throw e.renamed("case.creepage_ratio");
    if (e.field() == "creepage_ratio" && c.operating_point == OperatingPointKind::kAdhesionLimit)
      throw ValidationError("case.operating_point", "adhesion-limit",
                            "the motor reaches the adhesion-limit creepage below its breakdown torque", e.kind());
    throw;
  }
}

VerticalInteraction caseVertical(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w) {
  VerticalOptions o;
  o.elastic_modes = c.elastic_modes;
  o.damped = !c.vertical_undamped;
  return VerticalInteraction(w, SuspensionParameters::fromTable(t), ContactParameters::fromTable(t),
                             TrackParameters::fromTable(t, c.pads, c.track_damping), o);
}

RoughnessExcitation caseRoughness(const AnalysisCase& c) {
  RoughnessExcitation e = RoughnessExcitation::reference();
  if (c.roughness_file.empty()) {
    e.bands = RoughnessSpectrum::reference(c.roughness_column);
  } else {
    std::ifstream f(c.roughness_file);
    if (!f) throw ValidationError("case.roughness_file", "'" + c.roughness_file + "'", "a readable roughness table");
    std::stringstream ss;
    ss << f.rdbuf();
    e.bands = RoughnessSpectrum::parseCsv(ss.str(), c.roughness_column, c.roughness_file);
  }
  return e;
}

CaseExcitation caseExcitation(const AnalysisCase& c, double speed_m_s) {
  const RoughnessExcitation e = caseRoughness(c);
  e.requireSpeedInRange(speed_m_s, "case.speed_m_s");  // the running speed, given or of the operating point
  CaseExcitation x;
  x.lines = roughnessLines(e, speed_m_s, LineGrid{c.line_spacing_hz, c.max_frequency_hz});
  if (c.roughness_level_offset_db != 0.0) {
    // A level offset of L dB scales every amplitude by 10^(L/20) (bands and long waves alike).
    const double gain = std::pow(10.0, c.roughness_level_offset_db / 20.0);
    for (double& a : x.lines.amplitude_m) a *= gain;
    x.lines.provenance += "; level offset " + formatValue(c.roughness_level_offset_db) + " dB";
  }
  x.phases = drawPhases(x.lines.frequency_hz.size(), PhaseOptions{c.seed, c.equal_phases});
  return x;
}

RoughnessPhasors casePhasors(const AnalysisCase& c, double speed_m_s) {
  const CaseExcitation x = caseExcitation(c, speed_m_s);
  return roughnessPhasors(x.lines, x.phases);
}

std::string excitationKey(const AnalysisCase& c, double speed_m_s) {
  // Every field caseExcitation reads; numbers in the shortest exact form.
  return c.roughness_file + "\n" + c.roughness_column + "\n" + formatValue(c.roughness_level_offset_db) + "\n" +
         std::to_string(c.seed) + "\n" + (c.equal_phases ? "equal" : "random") + "\n" + formatValue(c.line_spacing_hz) +
         "\n" + formatValue(c.max_frequency_hz) + "\n" + formatValue(speed_m_s);
}

VerticalSpectra caseLoads(const AnalysisCase& c, const VerticalInteraction& vertical, double speed_m_s) {
  const CaseExcitation x = caseExcitation(c, speed_m_s);
  return responseSpectra(vertical, x.lines, x.phases);
}

LoadLinesAtSpeed caseLoadLines(const AnalysisCase& c, const VerticalInteraction& vertical) {
  // The vertical model is linear and its receptances do not depend on the speed (only the
  // roughness lines do): the contact force per unit roughness of each rail, once, on the lines'
  // frequencies n df (the same at every speed); then per speed only the roughness phasors.
  RoughnessPhasors unit = casePhasors(c, DriveParameters::kMinRunningSpeed_m_s);
  std::fill(unit.rail1.begin(), unit.rail1.end(), Complex(1.0));
  std::fill(unit.rail2.begin(), unit.rail2.end(), Complex(0.0));
  const VerticalSpectra from_rail1 = responseSpectra(vertical, unit, /*contact_only=*/true);
  std::swap(unit.rail1, unit.rail2);
  const VerticalSpectra from_rail2 = responseSpectra(vertical, unit, /*contact_only=*/true);
  return [c, from_rail1, from_rail2](double speed_m_s) {
    const RoughnessPhasors r = casePhasors(c, speed_m_s);
    require(r.frequency_hz == from_rail1.frequency_hz, "case.line_spacing_hz", c.line_spacing_hz,
            "roughness lines at n df, the same at every speed");
    VerticalSpectra out;
    out.description = "contact forces of the rough rails at V = " + formatValue(speed_m_s) + " m/s";
    out.frequency_hz = r.frequency_hz;
    for (int j = 0; j < 2; ++j) {
      const auto& h1 = from_rail1.at(VerticalOutput::kContactForce, j);
      const auto& h2 = from_rail2.at(VerticalOutput::kContactForce, j);
      auto& lines = out.lines[static_cast<int>(VerticalOutput::kContactForce)][j];
      lines.resize(r.frequency_hz.size());
      for (std::size_t n = 0; n < lines.size(); ++n) lines[n] = h1[n] * r.rail1[n] + h2[n] * r.rail2[n];
    }
    return out;
  };
}

ForcedResponseOptions caseTimeOptions(const AnalysisCase& c) {
  ForcedResponseOptions o;
  o.time_step_s = c.time_step_s;
  o.transient_s = c.transient_s;
  o.record_s = c.duration_s - c.transient_s;
  return o;
}

CaseModels assembleCase(const AnalysisCase& c) {
  c.validate();
  ParameterTable t = parameterTable(c);
  const WheelsetParameters w = caseWheelset(c, t);
  const OperatingPointResult op = resolveOperatingPoint(c, caseDriveBase(c, t, w));
  VerticalSpectra loads = caseLoads(c, caseVertical(c, t, w), op.speed_m_s);
  return CaseModels{std::move(t), w, op.static_friction, op.speed_m_s, op.model, op.regime, std::move(loads)};
}

OperatingPointResult caseOperatingPoint(const AnalysisCase& c, const ParameterTable& t) {
  return resolveOperatingPoint(c, caseDriveBase(c, t, caseWheelset(c, t)));
}

}  // namespace wheelset
