#pragma once
// Step control and limits shared by the branch continuations (equilibria and cycles): a
// pseudo-arclength predictor–corrector whose step grows after an easy correction and halves
// after a hard or failed one, between the primary parameter's bounds.

#include <string>

namespace wheelset::continuation {

struct ContinuationOptions {
  double parameter_min = 0;        // the branch stops where the primary parameter leaves
  double parameter_max = 1;        // [parameter_min, parameter_max]
  double initial_step = 1e-3;      // arclength ds of the first step (scaled units, below)
  double min_step = 1e-8;          // below it the branch stops ("step too small")
  double max_step = 5e-2;          // ds never exceeds it
  int max_points = 400;            // points on one branch, the start included
  int max_newton_iterations = 8;   // per corrector
  double newton_tolerance = 1e-9;  // on the scaled update's norm
  /// Weight of the primary parameter in the arclength (1: the parameter counts like one state
  /// component of the scaled unknowns).
  double parameter_weight = 1.0;
  /// Special points (Hopf, fold, period doubling, Neimark–Sacker) are located by secant
  /// iterations on their test function to |test| below this (relative to its scale).
  double locate_tolerance = 1e-10;
  int max_locate_iterations = 30;
  /// +1: the first step raises the primary parameter (where the start's tangent allows), -1 lowers it.
  int direction = +1;
  void validate(const std::string& field = "continuation") const;
};

/// Why a branch ended.
/// kAtEquilibrium: the cycles shrank back to an equilibrium (a Hopf point).
enum class BranchEnd { kParameterBound, kMaxPoints, kStepTooSmall, kClosed, kAtEquilibrium };
const char* toString(BranchEnd e);

}  // namespace wheelset::continuation
