#pragma once
// Translation of the analysis requests (AnalysisRequest, StartAnalysisRequest) into the
// library's analysis, case and options, with the server's size limits.

#include <string>

#include "wheelset/case/analyses.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::server {

inline constexpr int kMaxAnalysisOptions = 32;
inline constexpr std::size_t kMaxOptionTextLength = 256;
// A report must fit the 16 MiB message limit: grids and series are bounded before the work.
inline constexpr int kMaxReportGridPoints = 20000;       // FRF: 41 columns x 8 B x 20000 = 6.6 MB
inline constexpr double kMaxReportSeriesSamples = 4e5;   // forces: 3 columns x 8 B x 4e5 = 9.6 MB

struct AnalysisSpec {
  AnalysisKind kind = AnalysisKind::kModes;
  bool hopf = false;  // the optimiser's Hopf diagram (optimiser/hopf_report.hpp) instead of `kind`
  AnalysisCase analysis_case;
  AnalysisOptions options;
};

/// The request of a quick analysis RPC; ValidationError naming "case.<field>" or
/// "<prefix>options.<name>".
AnalysisSpec toAnalysis(const v1::AnalysisRequest& r, AnalysisKind kind, const std::string& prefix = "");
/// A StartAnalysis request ("analysis", "request.case...", "request.options..."): a solver
/// analysis, or "hopf".
AnalysisSpec toAnalysis(const v1::StartAnalysisRequest& r);

}  // namespace wheelset::server
