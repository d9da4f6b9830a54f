#pragma once
// Design optimisation of the drive (issue 8 §4): choose design variables (guidance stiffness,
// coupling damping, crown position, guidance damping, or any numeric case field / parameter
// key) to minimise a named output, linearised by default, over one or several scenarios
// (weighted mean or worst case), subject to bounds on named outputs at every scenario. The
// model evaluations of each gradient run as one batch over the cores; Ipopt behind nlp.hpp.
// Every optimum is re-checked in the time domain, next to the reference design.

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "wheelset/optimiser/batch_evaluation.hpp"
#include "wheelset/optimiser/nlp.hpp"

namespace wheelset::optimiser {

struct DesignVariable {
  std::string name;  // e.g. guidance_stiffness_n_m, coupling_damping_degree, crown_position_m
  double lower = 0, upper = 0;
  std::optional<double> start;  // default: the base case's value (clamped into the bounds)
};

struct Scenario {
  std::string name;
  AnalysisCase analysis_case;
  double weight = 1.0;
  /// false: only constraints are evaluated here (e.g. the stability margin on the descending
  /// branch), the scenario takes no part in the objective.
  bool in_objective = true;
};

/// lower <= output <= upper at the named scenario, or at every scenario when `scenario` is empty.
struct OutputBound {
  CaseOutput output = CaseOutput::kStabilityMargin;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::string scenario;
};

struct DesignProblem {
  std::vector<Scenario> scenarios;  // >= 1
  std::vector<DesignVariable> variables;
  CaseOutput objective = CaseOutput::kTractionForceRms;
  Aggregation aggregation = Aggregation::kWeightedMean;
  std::vector<OutputBound> constraints;
  void validate() const;
  /// Scenario indices taking part in the objective, in order.
  std::vector<std::size_t> objectiveScenarios() const;
  /// Every (bound, scenario) pair the bounds expand to, in order: the NLP's constraints.
  struct BoundAt {
    std::size_t bound, scenario;
  };
  std::vector<BoundAt> expandedConstraints() const;
  /// "stability_margin_per_s @ descending-branch".
  std::string constraintName(const BoundAt& c) const;

  /// The reference design problem (issue 16; README "The reference design problem"):
  ///  - variables k_y in [5, 60] MN/m, zeta_a in [0.01, 0.5], b in [l/4, l/2] (l from the set);
  ///  - objective: the mean linearised traction-force RMS at the adhesion limit with rigid and
  ///    with elastic pads (scenarios kRigidScenario, kElasticScenario);
  ///  - constraints: stability margin <= -3 1/s on the descending branch (creepage ratio 2 at the
  ///    reference mu_s: the adhesion-limit case's unless `base` sets one; kDescendingScenario), static guidance deflection <= 3 mm at the nominal
  ///    torque (the adhesion-limit regime carries it; kRigidScenario: one row, not one per pads).
  /// `base` supplies every other field (parameter set, excitation, grid); its pads and its
  /// operating point are the scenarios'.
  static DesignProblem reference(const AnalysisCase& base = AnalysisCase{});
  static constexpr const char* kRigidScenario = "adhesion-limit-rigid";
  static constexpr const char* kElasticScenario = "adhesion-limit-elastic";
  static constexpr const char* kDescendingScenario = "descending-branch";
  static constexpr double kReferenceMarginLimit = -3.0;            // 1/s: decay time <= 1/3 s
  static constexpr double kReferenceDescendingCreepageRatio = 2.0;  // well down the descending branch
  static constexpr double kReferenceDeflectionLimit = 3e-3;         // m: static guidance deflection
};

struct DesignOptions {
  /// nlp.tolerance is replaced by relative_tolerance x |objective of the reference design|:
  /// the outputs differ by orders of magnitude (N, 1/s), and the finite-difference gradients
  /// carry a relative noise of ~1e-7 (solver round-off over a 1e-5 step), so an absolute
  /// tolerance is either unreachable or meaningless.
  double relative_tolerance = 1e-6;
  NlpOptions nlp;
  int threads = 0;             // 0: all cores
  bool time_recheck = true;    // re-evaluate the optimum and the reference in the time domain
  /// The report at the optimum (compare table, constraints, sensitivities, flat directions);
  /// false for a solve that needs the optimum only (each point of a Pareto front).
  bool report = true;
};

struct DesignPoint {
  std::map<std::string, double> variables;
  double objective = 0;                      // aggregated, the optimised output
  double objective_time = std::numeric_limits<double>::quiet_NaN();  // its time-domain counterpart
  std::vector<double> scenario_objectives;
};

/// One constraint (a bound at a scenario) at the optimum and at the reference design.
struct ConstraintReport {
  std::string name;      // "output @ scenario"
  std::string output, scenario;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double value = 0, reference_value = 0;  // the output's unit
  /// Distance to the violated-side bound: >= 0 satisfied, < 0 violated by that much.
  double slack = 0, reference_slack = 0;
  bool active = false;       // on a bound within kActiveRelativeTolerance
  std::string active_bound;  // "upper" / "lower" when active
  /// d(optimal objective) / d(the active bound), objective units per output unit (0 when
  /// inactive): the Lagrange multiplier in the user's units.
  double sensitivity = 0;
};

/// One design variable at the optimum: where it sits, what moves the objective, what fixes it.
struct VariableReport {
  std::string name;
  double value = 0, lower = 0, upper = 0;
  std::string active_bound;      // "lower" / "upper" when on a bound
  double bound_sensitivity = 0;  // d(optimal objective)/d(that bound), objective units per variable unit
  double gradient = 0;           // d(objective)/d(variable) at the optimum, the same units
  /// The variable's feasible interval with the others held at the optimum, and what ends it:
  /// a constraint's name, or "bound".
  double feasible_lower = 0, feasible_upper = 0;
  std::string limited_below_by, limited_above_by;
  /// max - min of the objective over the variable's whole range and over its feasible interval
  /// (the others held; objective units). Flat: the whole-range variation is below
  /// kFlatRelativeVariation x the optimum; the objective then does not choose the value, the
  /// constraints do (any value in the feasible interval is as good).
  double objective_variation = 0, feasible_variation = 0;
  bool flat = false;
};

/// Every named output of one scenario at the optimum and at the reference design (the
/// coexistence margins only when the problem's objective or a constraint is one); an output
/// the model cannot give there (e.g. no oscillatory rebound mode) is absent from `values` and
/// carries its reason in `errors`.
struct ScenarioOutputs {
  std::string scenario;
  std::map<std::string, double> optimum, reference;
  std::map<std::string, std::string> optimum_errors, reference_errors;
};

/// An active constraint or bound within this fraction of its bound's magnitude (1 for a zero
/// bound) counts as active: Ipopt's interior point ends that close at its default complementarity
/// tolerance, the finite-difference gradients resolve no finer.
inline constexpr double kActiveRelativeTolerance = 1e-4;
/// Objective variation over a variable's feasible interval below this fraction of the optimum:
/// flat (0.1 %: less than the spread between the linearised and the time-domain RMS).
inline constexpr double kFlatRelativeVariation = 1e-3;
/// The report scans each variable's range at this many points for its feasible interval (an
/// interval of a few per cent of the range is seen), then bisects each end this many times (to
/// 1e-9 of the range); work_estimate.cpp counts them.
inline constexpr int kReportScanPoints = 41;
inline constexpr int kReportBisections = 30;

struct DesignResult {
  NlpStatus status = NlpStatus::kFailed;
  std::string message;
  DesignPoint optimum;
  DesignPoint reference;  // the base cases' own design
  int iterations = 0;
  int evaluations = 0;    // case evaluations (points x scenarios), the re-checks included
  std::vector<NlpProgress> history;
  // The report at the optimum (empty after a cancel or a failure).
  std::vector<ConstraintReport> constraints;
  std::vector<VariableReport> variable_reports;
  std::vector<ScenarioOutputs> outputs;
  /// max_j |(grad f - sum sensitivity x grad(active))_j| x range_j / |objective| at the optimum:
  /// the objective change over a variable's range that the active set leaves unexplained,
  /// relative to the optimum (near 0 at a KKT point; NaN when not computed).
  double kkt_residual = std::numeric_limits<double>::quiet_NaN();
};

/// The time-domain output that corresponds to a linearised one (itself if it has none).
CaseOutput timeDomainCounterpart(CaseOutput o);

DesignResult optimiseDesign(const DesignProblem& p, const DesignOptions& o = {});

}  // namespace wheelset::optimiser
