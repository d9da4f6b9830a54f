// A Pareto front's specification and its checks, apart from the front's solves (pareto.cpp,
// Ipopt): the server's request validation and the job worker of studies and fits then do not
// link Ipopt (as design_problem.cpp).
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/pareto.hpp"

namespace wheelset::optimiser {

std::string ParetoSpec::versusScenario() const {
  if (!versus_scenario.empty()) return versus_scenario;
  for (const auto& b : problem.constraints)
    if (b.output == versus && !b.scenario.empty()) return b.scenario;
  for (const auto& s : problem.scenarios)
    if (s.in_objective) return s.name;
  return problem.scenarios.empty() ? "" : problem.scenarios.front().name;
}

void ParetoSpec::validate() const {
  problem.validate();
  require(points >= 2, "pareto.points", points, "at least 2 points (the two anchors)");
  require(points <= 200, "pareto.points", points, "at most 200 points");
  require(versus != problem.objective, "pareto.versus", 0.0,
          std::string("an output other than the objective (") + info(problem.objective).name + ")");
  bool found = false;
  for (const auto& s : problem.scenarios) found = found || s.name == versusScenario();
  if (!found) throw ValidationError("pareto.versus_scenario", "'" + versus_scenario + "'", "the name of a scenario");
}

}  // namespace wheelset::optimiser
