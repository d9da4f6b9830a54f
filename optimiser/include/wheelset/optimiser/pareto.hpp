#pragma once
// The trade-off between two named outputs of a design problem (issue 16): the Pareto front of
// objective A against output B by the epsilon-constraint method. The problem's own objective is
// A; B is read at one scenario and lower is better (a stability margin: more negative). Two
// anchors bound the front: A's optimum without any bound on B (B_a there), and B's own
// minimum (B_min). The front is then min A subject to B <= eps_k for eps_k from B_a to B_min,
// each solve started from the previous point's optimum; a point that comes out dominated by
// its neighbour (a local optimum) is solved again from the neighbour's design. Every model
// evaluation of every solve runs in the batches over the cores (Ipopt itself is serialised).

#include <string>
#include <vector>

#include "wheelset/optimiser/design_optimisation.hpp"

namespace wheelset::optimiser {

/// Levels per variable of the grid that finds B's lower end (a minimisation of B meets the
/// same kink as the front, see pareto.cpp): 7^3 = 343 designs for the reference problem, ~1 s.
inline constexpr int kParetoAnchorLevels = 7;

struct ParetoSpec {
  DesignProblem problem;         // the objective A, the variables, the other constraints
  CaseOutput versus = CaseOutput::kStabilityMargin;
  std::string versus_scenario;   // "": the scenario of the problem's bound on B, else the first objective scenario
  int points = 12;               // >= 2, the anchors included
  void validate() const;         // ValidationError naming pareto.<field>
  /// The scenario B is read at (versus_scenario resolved).
  std::string versusScenario() const;
};

struct ParetoPoint {
  double bound = 0;      // eps: B <= bound (the B anchor: B's minimum itself)
  NlpStatus status = NlpStatus::kFailed;
  std::string message;
  std::map<std::string, double> variables;
  double objective = 0;  // A, aggregated as the problem says
  double versus = 0;     // B at the versus scenario
  bool dominated = false;  // another point has both A and B no worse and one better
};

struct ParetoResult {
  std::vector<ParetoPoint> points;  // in order of decreasing bound (from A's optimum to B's)
  std::string objective, versus, versus_scenario;  // output names and the scenario
  int evaluations = 0;  // case evaluations, every solve
  bool monotone = false;  // A never decreases as the bound on B tightens
};

/// Called after each point with the number done and the total.
using ParetoProgress = std::function<void(const ParetoPoint&, int done, int total)>;

ParetoResult paretoFront(const ParetoSpec& spec, const DesignOptions& options = {}, const ParetoProgress& progress = {});

}  // namespace wheelset::optimiser
