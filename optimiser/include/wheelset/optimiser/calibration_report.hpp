#pragma once
// The calibration of the reference set to the thesis's published figures (MODEL.md 6) as a
// report: what `wheelset calibrate` prints and writes, run locally or as a server job
// (StartAnalysis "calibrate"). Stages, each its own fit, starting from the previous stage's set:
//   1a bending   axle.bending_diameter to the bending frequencies
//   1b track     pad stiffnesses, ballast stiffness and sleeper mass to the wheelset-on-track
//                peaks and the rail anti-resonances
//   2  forced    guidance and coupling damping degrees, wheelset.modal_damping_ratio and the
//                roughness level offset to the forced-response RMS at the adhesion limit
// (calibration_report.cpp says why each stage is fitted as it is.)

#include <set>
#include <string>

#include "wheelset/case/analysis_options.hpp"
#include "wheelset/case/analysis_report.hpp"
#include "wheelset/optimiser/identification_report.hpp"

namespace wheelset::optimiser {

inline constexpr const char* kCalibrateAnalysis = "calibrate";
/// The published "motor torque" read as the torque the coupling transmits: it fits better
/// (calibration_report.cpp).
inline constexpr const char* kDefaultMotorTorqueReading = "coupling";
/// The calibrated parameter file and its residual table, as the report names them.
inline constexpr const char* kCalibratedParameterFile = "lema_calibrated.csv";
inline constexpr const char* kCalibratedResidualTable = "lema_calibrated_residuals";

/// stage (1 | all, default all), motor-torque-reading (electromagnetic | coupling).
const std::set<std::string>& calibrateOptionNames();

/// The option checks of calibrationReport (ValidationError naming the option).
void validateCalibration(const AnalysisOptions& options);

/// Runs the stages from the embedded reference set. Summary: status, stages (each
/// identificationJson with name, description; screening and determined when screened),
/// residuals, largest_deviation, roughness_level_offset_db, motor_torque_reading,
/// motor_torque_note, parameters_file and residual_table (null until written); stage and
/// command (the CLI command that reproduces it). File lema_calibrated.csv (-> /parameters_file)
/// and table lema_calibrated_residuals (-> /residual_table) when every stage succeeded.
AnalysisReport calibrationReport(const AnalysisOptions& options, int threads = 0, const FitMonitor& monitor = {});

}  // namespace wheelset::optimiser
