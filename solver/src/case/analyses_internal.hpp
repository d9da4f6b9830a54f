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

/// A frequency grid from the options fmin, fmax, points (with the analysis's defaults).
struct GridDefaults {
  double fmin_hz, fmax_hz;
  int points;
};
FrequencyGrid gridFromOptions(const AnalysisOptions& o, GridDefaults d);

/// The loss-of-contact warning every vertical analysis gives (fractions 0..1 of the time).
void warnContactLoss(AnalysisReport& r, const std::string& what, double fraction1, double fraction2);

}  // namespace wheelset::analyses
