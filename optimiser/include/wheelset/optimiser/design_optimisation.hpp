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
};

/// lower <= output <= upper at every scenario.
struct OutputBound {
  CaseOutput output = CaseOutput::kStabilityMargin;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct DesignProblem {
  std::vector<Scenario> scenarios;  // >= 1
  std::vector<DesignVariable> variables;
  CaseOutput objective = CaseOutput::kTractionForceRms;
  Aggregation aggregation = Aggregation::kWeightedMean;
  std::vector<OutputBound> constraints;
  void validate() const;
  /// The reference study: k_y in [5, 60] MN/m, zeta_a in [0.01, 0.5], b in [l/4, l/2] at the
  /// adhesion-limit reference case with elastic pads (l from the parameter set).
  static DesignProblem reference();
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
};

struct DesignPoint {
  std::map<std::string, double> variables;
  double objective = 0;                      // aggregated, the optimised output
  double objective_time = std::numeric_limits<double>::quiet_NaN();  // its time-domain counterpart
  std::vector<double> scenario_objectives;
};

struct DesignResult {
  NlpStatus status = NlpStatus::kFailed;
  std::string message;
  DesignPoint optimum;
  DesignPoint reference;  // the base cases' own design
  int iterations = 0;
  int evaluations = 0;    // case evaluations (points x scenarios), the re-checks included
  std::vector<NlpProgress> history;
};

/// The time-domain output that corresponds to a linearised one (itself if it has none).
CaseOutput timeDomainCounterpart(CaseOutput o);

DesignResult optimiseDesign(const DesignProblem& p, const DesignOptions& o = {});

}  // namespace wheelset::optimiser
