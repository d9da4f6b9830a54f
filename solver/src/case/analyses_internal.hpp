#pragma once
// The analyses behind runAnalysis (analyses.cpp), one file per model family.

#include "wheelset/case/analyses.hpp"
#include "wheelset/case/bifurcation.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/drive/start_up.hpp"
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
AnalysisReport campbell(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport startUp(const AnalysisCase& c, const AnalysisOptions& o);
AnalysisReport bifurcation(const AnalysisCase& c, const AnalysisOptions& o);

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

// The Campbell diagram's and the start-up's options (campbell_analysis.cpp, start_up_analysis.cpp),
// shared with their work estimates.
struct SpeedRange {
  double min_m_s = 0, max_m_s = 0;
  int count = 0;
};
/// Option `name` as V1:V2:N (m/s, points); ValidationError naming the option otherwise.
SpeedRange parseSpeedRange(const AnalysisOptions& o, const std::string& name);
inline constexpr int kCampbellMaxSpeeds = 5000;         // 5000 rows x 22 columns: well inside a report
CampbellOptions campbellOptions(const AnalysisOptions& o);
inline constexpr double kStartUpMaxSamples = 1.5e5;     // 16 columns x 8 B x 1.5e5 = 19 MB at most
inline constexpr int kStartUpCampbellSpeeds = 100;      // the critical speeds a start-up passes
StartUpOptions startUpOptions(const AnalysisCase& c, const AnalysisOptions& o);

// The bifurcation diagram's options (bifurcation_analysis.cpp), shared with its work estimate.
// Points per branch: 2000 rows x 15 columns per cycle branch is well inside a report, and at the
// largest steps-per-period (20000 RK4 steps of the 9 + 81 variational states per Newton iterate)
// a branch of 2000 cycles is hours of work: the budget refuses it before it starts.
inline constexpr int kBifurcationDefaultPoints = 400;  // ContinuationOptions{}.max_points
inline constexpr int kBifurcationMinPoints = 2, kBifurcationMaxPoints = 2000;
inline constexpr int kBifurcationMaxSegments = 64;
inline constexpr int kBifurcationMaxStepsPerPeriod = 20000;
inline constexpr double kBifurcationMaxPerturbation = 100.0;  // relative: the stick-slip cycle needs >= 2
/// Options parameter, from, to (required), second + second-range LO:HI, perturbation, points,
/// segments, steps-per-period: checked (ValidationError naming the option) before any work.
BifurcationRequest bifurcationRequest(const AnalysisCase& c, const AnalysisOptions& o);
nlohmann::json bifurcationRequestJson(const BifurcationRequest& r);

}  // namespace wheelset::analyses
