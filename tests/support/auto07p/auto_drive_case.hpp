#pragma once
// What the programs comparing our branches with AUTO-07p's share: the drive both continue (dry,
// on its descending branch, mu_s of the nominal adhesion limit, as drive.c's case-info gives
// AUTO), the one-branch request, its first cycle branch and the relative deviation printed.

#include <cmath>
#include <cstdio>
#include <string>

#include "wheelset/case/bifurcation.hpp"
#include "wheelset/drive/stationary_regime.hpp"

// The dry drive at `creepage_ratio` times the adhesion limit's creepage.
inline wheelset::AnalysisCase dryDescendingCase(double creepage_ratio) {
  wheelset::AnalysisCase c;
  c.operating_point = wheelset::OperatingPointKind::kCreepageRatio;
  c.creepage_ratio = creepage_ratio;
  c.static_friction = wheelset::staticFrictionForNominalAdhesionLimit(wheelset::RailCondition::kDry);
  return c;
}

// The equilibria in `parameter` from `from` to `to` and one cycle branch, from its first Hopf point.
inline wheelset::BifurcationRequest oneCycleBranch(const std::string& parameter, double from, double to,
                                                   int max_cycles, double max_step) {
  wheelset::BifurcationRequest r;
  r.parameter = parameter;
  r.from = from;
  r.to = to;
  r.max_cycle_branches = 1;
  r.cycles.max_points = max_cycles;
  r.cycles.max_step = max_step;
  return r;
}

// Prints "what: ours X, AUTO Y, relative R" (FAIL beyond `bound`); true within it.
inline bool reportAgainstAuto(const char* what, double ours, double theirs, double bound, const char* fmt) {
  const double rel = ours / theirs - 1;
  const bool ok = std::abs(rel) <= bound;
  std::printf("%-24s ours ", what);
  std::printf(fmt, ours);
  std::printf("  AUTO ");
  std::printf(fmt, theirs);
  std::printf("  relative %+.2e (bound %g)%s\n", rel, bound, ok ? "" : "  FAIL");
  return ok;
}
