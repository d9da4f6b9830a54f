#pragma once
// Internal: the feasible design of a full-factorial grid with the lowest last constraint value
// (the Pareto front's B anchor: the problem's last bound, set at +inf, carries B).

#include <map>
#include <string>

#include "wheelset/optimiser/design_optimisation.hpp"

namespace wheelset::optimiser::detail {

struct BestOnGrid {
  bool found = false;
  std::map<std::string, double> variables;
  double versus = 0;  // the last constraint's value there
  int evaluations = 0;
};

/// levels^n designs, one batch over the cores; feasible: every constraint but the last within
/// its bounds.
BestOnGrid bestOnGrid(const DesignProblem& p, int levels, int threads);

}  // namespace wheelset::optimiser::detail
