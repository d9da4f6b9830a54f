#pragma once
// The quick analyses of a case, each returning an AnalysisReport: the one implementation behind
// the CLI's commands (local or --server) and the server's unary RPCs. An analysis reads its case
// (validated) and its own options (grids, model choices; see analysisOptionNames), and assembles
// its models through case_models.hpp only.

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/analysis_options.hpp"
#include "wheelset/case/analysis_report.hpp"

namespace wheelset {

enum class AnalysisKind {
  kModes,        // torsion and bending natural frequencies of the free wheelset
  kReceptance,   // wheelset torsion or bending receptance table
  kTrack,        // rail point receptance and the track's characteristic frequencies
  kFrf,          // coupled vertical wheelset-bogie-track FRFs per unit roughness
  kSpectra,      // vertical response spectra for the case's roughness at its speed
  kForces,       // contact-force time series synthesised from those spectra
  kCreep,        // creep curve and adhesion limit at the operating point
  kStationary,   // stationary regimes, adhesion limit, nominal-torque speed against mu_s
  kStability,    // eigenvalues of the linearised drive at each stationary regime
  kForced,       // drive forced response at the operating point (linearised and/or time domain)
  kFreeMotion,   // nonlinear free motion of the drive from its perturbed regime, limit cycle
  kParameters,   // the parameter set the case resolves to (reference or file, with overrides)
  kMotor,        // torque-speed family of the converter-fed motor over supply frequencies
  kCampbell,     // Campbell diagram along the traction characteristic: modes against k f1, crossings
  kStartUp,      // start-up of the train from a speed to a target speed (time domain, a job)
  kBifurcation,  // numerical continuation: regime, Hopf points, limit cycles, two-parameter curves (a job)
};
std::string_view toString(AnalysisKind k);
/// By name ("modes", ..., "forced"); ValidationError naming `field` otherwise.
AnalysisKind parseAnalysisKind(std::string_view name, std::string_view field = "analysis");

/// The options an analysis reads besides its case (CLI spelling, without "--").
const std::set<std::string>& analysisOptionNames(AnalysisKind k);

/// Runs an analysis of a case. Unknown options, bad values and invalid cases are
/// ValidationError (named with the options' prefix or "case."; outsideDomain() for a case with no
/// stationary regime at its operating point); a case the model cannot solve is NumericalError
/// (ConvergenceError among them).
AnalysisReport runAnalysis(AnalysisKind k, const AnalysisCase& c, const AnalysisOptions& options);

/// True when the analysis integrates in time (forced with method time or both, free-motion,
/// start-up) or continues branches of limit cycles (bifurcation): the
/// server runs it as a job, not as a quick call.
bool isLongAnalysis(AnalysisKind k, const AnalysisOptions& options);

}  // namespace wheelset
