#pragma once
// Named outputs of an analysis case and their evaluation. A case evaluates only what the
// requested outputs need (no loads for a stability margin, no time integration for a
// linearised RMS), and the evaluator reuses the vertical loads when only drive fields change
// (the optimiser's inner loop varies guidance and coupling only).

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/drive_linear.hpp"

namespace wheelset {

enum class CaseOutput {
  // Forced response, linearised (frequency domain).
  kTractionForceRms, kMotorTorqueRms, kFrictionWheel1Rms, kFrictionWheel2Rms,
  // The same in the time domain (nonlinear, RK4).
  kTractionForceRmsTime, kMotorTorqueRmsTime, kFrictionWheel1RmsTime, kFrictionWheel2RmsTime,
  // Vertical response at the operating point's speed.
  kContactForceWheel1Rms, kContactForceWheel2Rms, kAxleBoxAccelerationWheel1Rms, kAxleBoxAccelerationWheel2Rms,
  // Linear stability of the regime: max Re(lambda), and the rebound and first-torsion frequencies.
  kStabilityMargin, kReboundFrequency, kTorsionFrequency,
  // The stationary regime and the operating point.
  kStationaryCreepage, kEfficiency, kStaticFriction, kSpeed,
  // The torque the coupling transmits at the wheelset, i T_a (motor torque above: i C_m),
  // linearised and time domain; appended so that the indices above do not move.
  kCouplingTorqueRms, kCouplingTorqueRmsTime,
  // The stationary regime's traction force 2F (what the guidance carries) and the static
  // deflection of the guidance under it, x_0 = 2F / (2 k_y) (two axle boxes in parallel).
  kStaticTractionForce, kStaticGuidanceDeflection,
  // Re(lambda) of the rebound and of the first torsion mode: the two modes that compete for the
  // stability margin on the descending branch; each smooth where their maximum has a kink.
  kReboundRealPart, kTorsionRealPart,
  // The converter's torque harmonics along the traction characteristic (the Campbell diagram,
  // campbell.hpp, 5-120 km/h): the largest linearised traction-force and coupling-torque
  // amplitudes, and the lowest speed where 6 f1 crosses the first torsion mode with the
  // coupling-torque amplitude there.
  kHarmonicTractionPeak, kHarmonicCouplingPeak, kTorsionCrossingSpeed, kTorsionCrossingCoupling,
  // The coexistence margin (bifurcation.hpp, coexistenceMargin): per damping degree of the drive,
  // the case's degree minus the degree above which every disturbance decays (the Hopf point, or
  // the fold of the cycles born at a subcritical one); the design's the smaller of the two, then
  // the coupling's and the guidance's.
  kCoexistenceMargin, kCoexistenceMarginCoupling, kCoexistenceMarginGuidance,
};
inline constexpr int kCaseOutputCount = 32;

/// What computing an output takes, cheapest first: the evaluator does exactly this work for it
/// (and shares it between the outputs that need the same), so the class is also what a study or
/// an optimisation over the output costs per case.
enum class OutputCost {
  kStationary,              // the stationary regime at the operating point only
  kEigenvalues,             // + the linearised drive's eigenvalues
  kVerticalLoads,           // + the vertical wheel-rail response spectra (the contact forces)
  kLinearForcedResponse,    // + the vertical loads, then the drive's linearised forced response
  kCampbellDiagram,         // the controlled regime, eigenvalues and harmonic responses along the speed range
  kTimeIntegration,         // + the vertical loads, then the drive's nonlinear time integration (RK4)
  kBifurcation,             // the regime continued in each damping degree, a subcritical Hopf point's cycles
};
struct OutputCostInfo {
  OutputCost cost;
  const char* name;     // e.g. "time-domain integration"
  const char* work;     // what the evaluator computes
  /// Wall time of one case evaluated for an output of this class alone, measured on the
  /// reference machine (2 cores, one thread; the adhesion-limit reference case, elastic pads,
  /// default resolution and 30 s record): a rough figure to plan a study with, not a bound.
  /// The bifurcation class's is a case whose Hopf point is subcritical (its cycles continued
  /// through their fold; the adhesion limit has no Hopf point and takes about 0.01 s).
  double typical_seconds;
};
const std::vector<OutputCostInfo>& outputCosts();
const OutputCostInfo& info(OutputCost c);

struct CaseOutputInfo {
  CaseOutput output;
  const char* name;  // JSON / CLI name, with the unit
  const char* unit;
  const char* meaning;
  OutputCost cost;   // what the evaluator computes for it
};
const std::vector<CaseOutputInfo>& caseOutputs();
const CaseOutputInfo& info(CaseOutput o);
/// By name; ValidationError naming `field` and listing the known names otherwise.
CaseOutput parseCaseOutput(const std::string& name, const std::string& field = "output");

/// Linearised outputs (cost class kLinearForcedResponse: traction_force_rms_n, motor_torque_rms_nm,
/// friction_wheel*_rms_n, coupling_torque_rms_nm) are the steady response about the stationary
/// regime; they describe one only when that regime is stable: its stability margin
/// (stability_margin_per_s, the largest real part of the linearised drive's eigenvalues, 1/s)
/// <= 0. Above 0 a disturbance grows (e.g. into a stick-slip limit cycle) and the numbers are
/// not what the drive does; the time-domain outputs, free-motion and bifurcation say what it does.
bool linearOutputsDescribeSteadyState(double stability_margin_per_s);
/// The warning such a case carries (CaseEvaluation::warnings, the forced analysis's report):
/// the margin, the rule and what to use instead; `outputs` names the linearised outputs concerned
/// (empty: "the linearised outputs").
std::string unstableRegimeWarning(double stability_margin_per_s, const std::vector<std::string>& outputs = {});

/// The result of one case: the requested outputs by name, and what was found on the way.
struct CaseEvaluation {
  std::map<std::string, double> values;  // output name -> value (SI, see caseOutputs())
  double static_friction = 0;
  double speed_m_s = 0;
  StationaryRegime regime;
  std::optional<StabilityResult> stability;
  std::optional<LinearForcedResponse> linear;
  std::optional<ForcedResponse> time;
  std::string model;                     // the drive model's description
  /// What a reader of the values must know: a linearised output requested about an unstable
  /// regime (unstableRegimeWarning). The values themselves are as without it.
  std::vector<std::string> warnings;
  /// With the converter's torque harmonics (CaseEvaluator's torque_harmonics): their amplitudes
  /// (converter.*) and the fixed supply's frequency f1 they pulsate at; the forced responses
  /// (linear and time) and their RMS outputs include them.
  std::optional<TorqueHarmonics> harmonics;
  double supply_frequency_hz = 0;
};

/// Evaluates cases; keeps the vertical loads of the last case and reuses them when the next
/// case differs only in fields the loads do not depend on (drive damping, guidance, motor at
/// the same speed). One evaluator per thread: it is not thread-safe, and reuse never changes a
/// result (the loads are a deterministic function of the fields compared).
class CaseEvaluator {
 public:
  /// keep_spectra: CaseEvaluation::linear keeps its line spectra and CaseEvaluation::time its
  /// amplitude spectra (the forced analysis's tables); an objective needs the RMS only.
  /// torque_harmonics: the forced responses carry the converter's torque harmonics at 6 f1 and
  /// 12 f1 of the motor's fixed supply (drive_forced_response.hpp; the forced analysis's option
  /// harmonics); off, every output as without them.
  explicit CaseEvaluator(bool keep_spectra = false, bool torque_harmonics = false)
      : keep_spectra_(keep_spectra), torque_harmonics_(torque_harmonics) {}
  /// Throws ValidationError for a bad case, NumericalError (with the operating point as its
  /// context) for a case the model could not solve.
  CaseEvaluation evaluate(const AnalysisCase& c, const std::vector<CaseOutput>& outputs);
  /// How often the vertical loads were computed and reused (for tests and benchmarks).
  int verticalComputations() const { return computed_; }
  int verticalReuses() const { return reused_; }

 private:
  // evaluate() on a validated case; `context` gains the resolved operating point.
  CaseEvaluation evaluateValid(const AnalysisCase& c, const std::vector<CaseOutput>& outputs, std::string& context);
  bool keep_spectra_ = false;
  bool torque_harmonics_ = false;
  std::string loads_key_;
  std::optional<VerticalSpectra> loads_;
  bool loads_full_ = false;  // every vertical output, not the contact force only
  // The roughness phasors depend on the excitation fields and the speed only: a new design
  // point (e.g. another crown position) keeps them.
  std::string phasors_key_;
  std::optional<RoughnessPhasors> phasors_;
  VerticalWorkspace vertical_workspace_;  // scratch of the loads' computation
  int computed_ = 0, reused_ = 0;
};

}  // namespace wheelset
