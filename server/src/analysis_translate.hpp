#pragma once
// Translation of the analysis requests (AnalysisRequest, StartAnalysisRequest) into the
// library's analysis, case and options, with the server's size limits.

#include <string>

#include <vector>

#include "wheelset/case/analyses.hpp"
#include "wheelset/optimiser/identification_report.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

inline constexpr int kMaxAnalysisOptions = 32;
// An option's text: a number or a name, or identify's list of free parameters (some 40
// characters each).
inline constexpr std::size_t kMaxOptionTextLength = 4096;
// Measurement files of one identification, and the length of a kind or origin.
inline constexpr int kMaxMeasurements = 32;
inline constexpr std::size_t kMaxMeasurementNameLength = 256;
// A report must fit the 16 MiB message limit: grids and series are bounded before the work.
inline constexpr int kMaxReportGridPoints = 20000;       // FRF: 41 columns x 8 B x 20000 = 6.6 MB
inline constexpr double kMaxReportSeriesSamples = 4e5;   // forces: 3 columns x 8 B x 4e5 = 9.6 MB
inline constexpr double kMaxReportMotorRows = 1e5;       // motor: 8 columns x 8 B x 1e5 = 6.4 MB

struct AnalysisSpec {
  AnalysisKind kind = AnalysisKind::kModes;
  /// "" for the solver's analysis `kind`, or the optimiser's report: "hopf" (hopf_report.hpp),
  /// "identify" (identification_report.hpp) or "calibrate" (calibration_report.hpp).
  std::string optimiser_analysis;
  AnalysisCase analysis_case;
  AnalysisOptions options;
  std::vector<optimiser::MeasurementText> measurements;  // identify only
};

/// The request of a quick analysis RPC; ValidationError naming "case.<field>" or
/// "<prefix>options.<name>".
AnalysisSpec toAnalysis(const v1::AnalysisRequest& r, AnalysisKind kind, const std::string& prefix = "");
/// A StartAnalysis request ("analysis", "request.case...", "request.options...",
/// "request.measurements..."): a solver analysis, or "hopf", "identify" or "calibrate".
AnalysisSpec toAnalysis(const v1::StartAnalysisRequest& r);

}  // namespace wheelset::server
