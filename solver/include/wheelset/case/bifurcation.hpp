#pragma once
// The bifurcation diagram of a case's drive (the `bifurcation` analysis): the stationary regime
// continued in one case field or parameter key, its Hopf points and folds, the branches of
// limit cycles born at the Hopf points (or from a cycle found by a time simulation), and, with a
// second parameter, the curves of Hopf points and of folds of cycles in the plane of the two:
// where a stable regime and a stable stick–slip cycle coexist.

#include <optional>
#include <string>
#include <vector>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/continuation/drive_system.hpp"
#include "wheelset/continuation/two_parameter.hpp"

namespace wheelset {

struct BifurcationRequest {
  std::string parameter;         // a numeric case field or parameter key (AnalysisCase::set)
  double from = 0, to = 0;       // the branch runs from `from` (where it starts) towards `to`
  std::string second;            // "" or a second field or key: two-parameter curves
  double second_from = 0, second_to = 0;
  /// Also continue the cycle a time simulation reaches from the regime perturbed by this
  /// relative amount (free-motion's --perturbation), at `from`; none when unset.
  std::optional<double> simulation_perturbation;
  int max_cycle_branches = 4;    // Hopf points whose cycles are continued, in branch order
  continuation::ContinuationOptions equilibria;  // bounds set from from/to
  continuation::ContinuationOptions cycles;      // bounds set from from/to
  continuation::ShootingOptions shooting;
  void validate() const;  // ValidationError naming bifurcation.<field>
};

struct BifurcationDiagram {
  std::string parameter, second;
  double speed_m_s = 0;  // at `from`
  continuation::EquilibriumBranch equilibria;
  /// One per continued Hopf point (hopf_index: its index in equilibria.points), and last the
  /// simulation's cycle when asked (hopf_index = -1).
  struct CycleBranchOf {
    int hopf_index = -1;
    continuation::CycleBranch branch;
  };
  std::vector<CycleBranchOf> cycle_branches;
  std::vector<continuation::TwoParameterCurve> hopf_curves;  // with a second parameter
  std::vector<continuation::TwoParameterCurve> fold_curves;  // folds of cycles, idem
};

/// The drive of the case as a family over (parameter, second): the case with both set
/// (AnalysisCase::set), its operating point resolved (resolveOperatingPoint). Damping degrees
/// take a fast path (the regime does not depend on them).
continuation::DriveFamily caseDriveFamily(const AnalysisCase& c, const std::string& parameter,
                                          const std::string& second = "");

BifurcationDiagram bifurcationDiagram(const AnalysisCase& c, const BifurcationRequest& r);

/// The coexistence margin of a design (named output coexistence_margin), per damping degree of
/// the drive (coupling zeta_a, guidance zeta_y): the case's degree minus the degree above which
/// every disturbance decays — the larger of the Hopf point (where the regime loses stability,
/// continuing the degree down from 0.5) and, when that Hopf bifurcation is subcritical, the fold
/// of the cycles born there (the unstable cycles live above the Hopf point and fold back into
/// stable stick–slip cycles: between the two, a stable regime and a stable cycle coexist). The
/// margin is the smaller of the two: positive, a disturbance of any size decays; negative, a
/// large enough one tips the drive into a limit cycle (or the regime is unstable).
struct DampingBoundary {
  std::string parameter;       // coupling_damping_degree or guidance_damping_degree
  double degree = 0;           // the case's
  double hopf_degree = -1;     // -1: no Hopf point in [0, 0.5]
  double fold_degree = -1;     // -1: no fold of cycles (supercritical, or no Hopf point)
  double first_lyapunov = 0;   // at the Hopf point
  double hopf_frequency_hz = 0;
  double margin = 0;           // degree - max(hopf, fold); the degree itself without a Hopf
                               // point and a stable regime; -1 without one and unstable
};
struct CoexistenceMargin {
  /// min of the two boundaries' margins, 1; when only one degree has a Hopf point and the other's
  /// margin is -1 (unstable at every degree of it, for want of the first), the first's.
  double margin = 0;
  DampingBoundary coupling, guidance;
};
CoexistenceMargin coexistenceMargin(const AnalysisCase& c);

}  // namespace wheelset
