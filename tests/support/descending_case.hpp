#pragma once
// The reference descending regime of the coexistence-margin tests (test_coexistence_output,
// optimiser/test_coexistence_design): creepage ratio 2 at mu_s 0.29585 (the hopf command's),
// where both Hopf points are supercritical, and its guidance Hopf point as the continuation
// finds it (2026-12-17), to 1e-6: the equilibrium branch locates it far finer; the tolerance
// pins the outputs to the diagram, not to the continuation's last digits.

#include "wheelset/case/analysis_case.hpp"

namespace wheelset {

inline AnalysisCase referenceDescendingCase() {
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = 2.0;
  c.static_friction = 0.29585;
  return c;
}

inline constexpr double kDescendingCouplingHopf = 0.012139, kDescendingGuidanceHopf = 0.016339, kDescendingHopfTol = 1e-6;

}  // namespace wheelset
