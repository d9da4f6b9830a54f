#pragma once
// The Hopf diagram of a case as a report (the `hopf` command's output, locally or as a server
// job), its points spread over the cores. Options: parameter coupling|guidance (default
// coupling), degrees (comma-separated, strictly increasing), duration and perturbation of each
// point's free motion. The case gives the drive and the creepage ratio kappa (its
// creepage-ratio operating point; default 2: the descending branch); mu_s defaults to the
// reference case's (the adhesion limit carries the nominal torque).

#include <set>
#include <string>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/analysis_options.hpp"
#include "wheelset/case/analysis_report.hpp"

namespace wheelset::optimiser {

inline constexpr const char* kHopfAnalysis = "hopf";
inline constexpr const char* kDefaultHopfDegrees = "0,0.005,0.01,0.015,0.02,0.03,0.05";
const std::set<std::string>& hopfOptionNames();
/// Every check that needs no model (options, degrees, the case's operating point), so that a
/// bad request is refused before its job starts; ValidationError naming the option.
void validateHopf(const AnalysisCase& c, const AnalysisOptions& o);
/// threads: 0 = all cores.
AnalysisReport hopfReport(const AnalysisCase& c, const AnalysisOptions& o, int threads = 0);

}  // namespace wheelset::optimiser
