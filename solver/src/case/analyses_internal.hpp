#pragma once
// The analyses behind runAnalysis (analyses.cpp), one file per model family.

#include "wheelset/case/analyses.hpp"
#include "wheelset/numerics/frequency_grid.hpp"

namespace wheelset::analyses {

AnalysisReport modes(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport receptance(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport track(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport frf(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport spectra(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport forces(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport creep(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport stationary(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport stability(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport forced(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport freeMotion(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport parameters(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport motor(const AnalysisCase& c, const AnalysisOptions& o);

/// A frequency grid from the options fmin, fmax, points (with the analysis's defaults).
struct GridDefaults {
  double fmin_hz, fmax_hz;
  int points;
};
FrequencyGrid gridFromOptions(const AnalysisOptions& o, GridDefaults d);

// The analyses' default grids and series (shared with their work estimates, work_estimate.cpp).
inline constexpr GridDefaults kTrackGrid{1.0, 700.0, 2000};
inline constexpr GridDefaults kFrfGrid{0.5, 700.0, 4000};
inline constexpr GridDefaults kReceptanceGrid{1.0, 1000.0, 2000};
inline constexpr double kForcesSampleRate_hz = 10000.0;
inline constexpr double kForcesDuration_s = 5.0;
inline constexpr double kForcedHistory_s = 2.0;  // seconds of the record written as time histories

// The motor's torque-speed family (converter_analyses.cpp): its options, shared with its estimate.
inline constexpr double kFig47SupplyFrequencies_hz[] = {25.0, 45.0, 48.0, 50.0};  // thesis §6.2
inline constexpr int kMotorDefaultPoints = 201, kMotorMinPoints = 3, kMotorMaxPoints = 10000;
inline constexpr int kMotorMaxSupplyFrequencies = 20;
inline constexpr double kMotorMaxSupplyFrequency_hz = 400.0;  // beyond any traction converter's output
inline constexpr int kMotorTableColumns = 8;
struct MotorFamilyOptions {
  std::vector<double> supply_frequencies_hz;  // empty: Fig. 47's and the nominal supply
  int points = kMotorDefaultPoints;           // rotor speeds per curve
};
/// options supply-frequency (comma-separated, Hz) and points, checked.
MotorFamilyOptions motorFamilyOptions(const AnalysisOptions& o);

/// The loss-of-contact warning every vertical analysis gives (fractions 0..1 of the time).
void warnContactLoss(AnalysisReport& r, const std::string& what, double fraction1, double fraction2);

}  // namespace wheelset::analyses
