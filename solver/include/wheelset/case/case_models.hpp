#pragma once
// Assembly of the models of an analysis case: the one place where a case's fields become
// parameter structs and models (no front-end does this). Each step is a function of the case
// alone, so a caller can reuse a step whose inputs did not change (the evaluator keeps the
// vertical loads when only drive fields change).

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/drive/drive_forced_response.hpp"
#include "wheelset/vertical/roughness.hpp"
#include "wheelset/drive/start_up.hpp"
#include "wheelset/drive/stationary_regime.hpp"
#include "wheelset/drive/supply_motor.hpp"
#include "wheelset/drive/traction_control.hpp"
#include "wheelset/vertical/vertical_interaction.hpp"

namespace wheelset {

/// The case's parameter set before overrides: the embedded reference or its parameter file.
ParameterTable baseParameterTable(const AnalysisCase& c);
/// With the overrides applied (each must name an existing key: ValidationError otherwise; the
/// optional viscous track damping keys of track_damping_keys.hpp are added when absent).
ParameterTable parameterTable(const AnalysisCase& c);

/// Every parameter struct of the case built and checked (wheelset, drive, motor, creep, contact,
/// suspension, track): a bad parameter value is a ValidationError naming the parameter, before
/// any model is solved (the server checks a request's overrides with it).
void validateCaseParameters(const AnalysisCase& c);

/// Wheelset of the case: the set's, with the case's wear and crown position (and, when the drive
/// is undamped, no torsion modal damping).
WheelsetParameters caseWheelset(const AnalysisCase& c, const ParameterTable& t);

/// The drive at the set's nominal speed with the case's damping, guidance, static friction
/// (when given) and motor model.
DriveModel caseDriveBase(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w);

/// The motor on the converter (motor.* keys, the case's R1 / X): at its nominal supply the
/// motor of caseDriveBase.
SupplyMotor caseSupplyMotor(const AnalysisCase& c, const ParameterTable& t);

/// The operating point resolved: static friction, speed, the model there and its regime.
struct OperatingPointResult {
  double static_friction = 0;  // mu_s = mu_0 in use
  double speed_m_s = 0;
  DriveModel model;
  StationaryRegime regime;
};
OperatingPointResult resolveOperatingPoint(const AnalysisCase& c, const DriveModel& base);
/// The operating point of the case's own drive (caseDriveBase of its wheelset), from its table.
OperatingPointResult caseOperatingPoint(const AnalysisCase& c, const ParameterTable& t);

/// The vertical wheelset-bogie-track model of the case (pads, track damping, damping on/off).
VerticalInteraction caseVertical(const AnalysisCase& c, const ParameterTable& t, const WheelsetParameters& w);
/// The roughness excitation (table, column, level offset) and its lines and phases at speed V.
RoughnessExcitation caseRoughness(const AnalysisCase& c);
struct CaseExcitation {
  RoughnessLines lines;
  RailPhases phases;
};
CaseExcitation caseExcitation(const AnalysisCase& c, double speed_m_s);
/// The same as complex line amplitudes per rail (what the vertical model multiplies).
RoughnessPhasors casePhasors(const AnalysisCase& c, double speed_m_s);
/// The fields (with the speed) the excitation depends on, as text: equal keys, equal phasors.
std::string excitationKey(const AnalysisCase& c, double speed_m_s);
/// The contact-force (and other vertical) response lines at speed V.
VerticalSpectra caseLoads(const AnalysisCase& c, const VerticalInteraction& vertical, double speed_m_s);

/// The contact-force lines at any speed (the start-up's loads): equal to caseLoads' contact
/// force, with the vertical model solved once for all speeds.
LoadLinesAtSpeed caseLoadLines(const AnalysisCase& c, const VerticalInteraction& vertical);

/// Time-domain options of the case (record = duration - transient).
ForcedResponseOptions caseTimeOptions(const AnalysisCase& c);

/// Everything the drive analyses of a case need, assembled in one call.
struct CaseModels {
  ParameterTable table;
  WheelsetParameters wheelset;
  double static_friction = 0;
  double speed_m_s = 0;
  DriveModel model;
  StationaryRegime regime;
  VerticalSpectra loads;
};
CaseModels assembleCase(const AnalysisCase& c);

}  // namespace wheelset
