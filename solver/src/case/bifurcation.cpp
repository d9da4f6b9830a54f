#include "wheelset/case/bifurcation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using namespace continuation;

void BifurcationRequest::validate() const {
  require(!parameter.empty(), "bifurcation.parameter", NAN, "bifurcation.parameter names a case field or parameter key");
  requireFinite("bifurcation.from", from);
  requireFinite("bifurcation.to", to);
  require(from != to, "bifurcation.to", to, "bifurcation.to differs from bifurcation.from (" + formatValue(from) + ")");
  if (!second.empty()) {
    require(second != parameter, "bifurcation.second", NAN, "bifurcation.second differs from bifurcation.parameter");
    requireFinite("bifurcation.second_from", second_from);
    requireFinite("bifurcation.second_to", second_to);
    require(second_from != second_to, "bifurcation.second_to", second_to,
            "bifurcation.second_to differs from bifurcation.second_from (" + formatValue(second_from) + ")");
  }
  if (simulation_perturbation) requirePositive("bifurcation.perturbation", *simulation_perturbation);
  require(max_cycle_branches >= 0 && max_cycle_branches <= 16, "bifurcation.max_cycle_branches", max_cycle_branches,
          "0 <= bifurcation.max_cycle_branches <= 16");
  equilibria.validate("bifurcation.equilibria");
  cycles.validate("bifurcation.cycles");
  shooting.validate("bifurcation.shooting");
}

namespace {

bool isDampingDegree(const std::string& name) {
  return name == "coupling_damping_degree" || name == "guidance_damping_degree";
}

// The damping degree the parameter sets, applied after the case is built: it acts even where the
// case says --undamped (which zeroes every degree it does not name).
DriveModel withDegree(const DriveModel& m, const std::string& name, double value) {
  DriveParameters d = m.drive();
  (name == "coupling_damping_degree" ? d.coupling_damping_degree : d.guidance_damping_degree) = value;
  return m.withDrive(d);
}

OperatingPointResult caseOperatingPoint(const AnalysisCase& c) { return wheelset::caseOperatingPoint(c, parameterTable(c)); }

AnalysisCase caseAt(AnalysisCase c, const std::string& parameter, const std::string& second, const Parameters& p) {
  c.set(parameter, p.primary);
  if (!second.empty()) c.set(second, p.secondary);
  return c;
}

}  // namespace

DriveFamily caseDriveFamily(const AnalysisCase& c, const std::string& parameter, const std::string& second) {
  c.validate();
  const bool fast = isDampingDegree(parameter) && (second.empty() || isDampingDegree(second));
  if (fast) {
    // The regime does not depend on the damping: build the case once, change the degrees only.
    const auto base = std::make_shared<const DriveModel>(caseOperatingPoint(c).model);
    return [base, parameter, second](const Parameters& p) {
      DriveModel m = withDegree(*base, parameter, p.primary);
      return second.empty() ? m : withDegree(m, second, p.secondary);
    };
  }
  return [c, parameter, second](const Parameters& p) {
    AnalysisCase at = caseAt(c, parameter, second, p);
    at.validate();
    DriveModel m = caseOperatingPoint(at).model;
    if (isDampingDegree(parameter)) m = withDegree(m, parameter, p.primary);
    if (isDampingDegree(second)) m = withDegree(m, second, p.secondary);
    return m;
  };
}

namespace {

ContinuationOptions bounded(ContinuationOptions o, double from, double to) {
  o.parameter_min = std::min(from, to);
  o.parameter_max = std::max(from, to);
  o.direction = to > from ? +1 : -1;
  return o;
}

// The cycle a time simulation reaches from the regime at p perturbed by `perturbation`, both
// ways along the branch through it (the reverse half first, reversed).
CycleBranch simulatedCycleBranch(const DriveSystem& sys, const StationaryRegime& regime, const Parameters& p,
                                 double perturbation, const ContinuationOptions& o, const ShootingOptions& so) {
  FreeMotionOptions fm;
  fm.perturbation = perturbation;
  const FreeMotionResult f = freeMotion(*sys.model(p), regime, fm);
  requireInDomain(f.cycle.exists && f.cycle.frequency_hz > 0, "bifurcation.perturbation", perturbation,
                  "the free motion from the regime perturbed by it ends on a limit cycle (it " + f.cycle.state + ")");
  const Cycle start = correctCycle(sys, f.final_state, 1.0 / f.cycle.frequency_hz, p, so);
  ContinuationOptions back = o;
  back.direction = -o.direction;
  CycleBranch reverse = continueCycles(sys, start, back, so);
  CycleBranch forward = continueCycles(sys, start, o, so);
  CycleBranch joined;
  for (auto it = reverse.cycles.rbegin(); it != reverse.cycles.rend(); ++it) joined.cycles.push_back(*it);
  const std::size_t offset = joined.cycles.size() - 1;  // the start, shared
  for (auto k : reverse.special) joined.special.push_back(reverse.cycles.size() - 1 - k);
  for (std::size_t k = 1; k < forward.cycles.size(); ++k) joined.cycles.push_back(forward.cycles[k]);
  for (auto k : forward.special)
    if (k > 0) joined.special.push_back(offset + k);
  std::sort(joined.special.begin(), joined.special.end());
  joined.end = forward.end;
  return joined;
}

}  // namespace

BifurcationDiagram bifurcationDiagram(const AnalysisCase& c, const BifurcationRequest& r) {
  r.validate();
  c.validate();
  BifurcationDiagram d;
  d.parameter = r.parameter;
  d.second = r.second;
  const Parameters p0{r.from, r.second.empty() ? 0.0 : r.second_from};
  const DriveSystem sys(caseDriveFamily(c, r.parameter, r.second), r.parameter, r.second);
  const OperatingPointResult op = caseOperatingPoint(caseAt(c, r.parameter, r.second, p0));
  d.speed_m_s = op.speed_m_s;
  d.equilibria = continueEquilibria(sys, toVector(op.regime.state), p0, bounded(r.equilibria, r.from, r.to));
  const ContinuationOptions cycle_options = bounded(r.cycles, r.from, r.to);
  for (std::size_t k : d.equilibria.special) {
    const EquilibriumPoint& e = d.equilibria.points[k];
    if (e.event != EquilibriumEvent::kHopf) continue;
    if (static_cast<int>(d.cycle_branches.size()) >= r.max_cycle_branches) break;
    d.cycle_branches.push_back({static_cast<int>(k), continueCyclesFromHopf(sys, e, cycle_options, r.shooting)});
  }
  if (r.simulation_perturbation)
    d.cycle_branches.push_back(
        {-1, simulatedCycleBranch(sys, op.regime, p0, *r.simulation_perturbation, cycle_options, r.shooting)});
  if (!r.second.empty()) {
    TwoParameterOptions two;
    two.secondary_min = std::min(r.second_from, r.second_to);
    two.secondary_max = std::max(r.second_from, r.second_to);
    two.curve = cycle_options;
    // A curve's points cost a few shootings each: longer steps than a branch's (its unknowns
    // change smoothly along it), the corrector's jump guard still applies.
    constexpr double kCurveStepFactor = 5;
    two.curve.max_step = kCurveStepFactor * cycle_options.max_step;
    // The first step a tenth of the longest: from a branch's 1e-3 the growth by 1.5 a step takes
    // 15 points each way to reach 0.5, most of a fold curve's cost.
    constexpr double kFirstCurveStep = 0.1;  // of the longest
    two.curve.initial_step = std::max(cycle_options.initial_step, kFirstCurveStep * two.curve.max_step);
    for (std::size_t k : d.equilibria.special)
      if (d.equilibria.points[k].event == EquilibriumEvent::kHopf)
        d.hopf_curves.push_back(continueHopfCurve(sys, d.equilibria.points[k], two));
    for (const auto& b : d.cycle_branches)
      for (std::size_t k : b.branch.special)
        if (b.branch.cycles[k].event == CycleEvent::kFold)
          d.fold_curves.push_back(continueCycleFoldCurve(sys, b.branch.cycles[k], two, r.shooting));
  }
  return d;
}

namespace {

DampingBoundary dampingBoundary(const AnalysisCase& c, const std::string& parameter, double degree) {
  // The regime does not change with the degree, only its stability: the equilibrium branch from
  // a degree well above any drive's (0.1 in the set) down to none finds the Hopf point.
  constexpr double kHighestDegree = 0.5;
  DampingBoundary b;
  b.parameter = parameter;
  b.degree = degree;
  ContinuationOptions eq;
  eq.max_step = 0.02;
  const DriveSystem sys(caseDriveFamily(c, parameter), parameter);
  const Parameters p0{kHighestDegree, 0.0};
  const OperatingPointResult op = caseOperatingPoint(caseAt(c, parameter, "", p0));
  const EquilibriumBranch branch = continueEquilibria(sys, toVector(op.regime.state), p0, bounded(eq, kHighestDegree, 0.0));
  const EquilibriumPoint* hopf = nullptr;  // the first from above: where the regime loses stability
  for (std::size_t k : branch.special)
    if (branch.points[k].event == EquilibriumEvent::kHopf) {
      hopf = &branch.points[k];
      break;
    }
  if (!hopf) {
    b.margin = branch.points.front().stable() ? degree : -1.0;
    return b;
  }
  b.hopf_degree = hopf->parameters.primary;
  b.first_lyapunov = hopf->first_lyapunov;
  b.hopf_frequency_hz = hopf->hopf_frequency_rad_s / (2 * std::numbers::pi);
  double boundary = b.hopf_degree;
  if (hopf->first_lyapunov > 0) {
    // Only the cycles above the Hopf point matter (the unstable ones and the fold); the stable
    // ones below it, back towards no damping, would cost as much again.
    constexpr double kBelowHopf = 0.01;  // damping degree: room for the branch's first steps
    const CycleBranch cycles = continueCyclesFromHopf(
        sys, *hopf, bounded(ContinuationOptions{}, std::max(0.0, b.hopf_degree - kBelowHopf), kHighestDegree));
    for (std::size_t k : cycles.special)
      if (cycles.cycles[k].event == CycleEvent::kFold) b.fold_degree = std::max(b.fold_degree, cycles.cycles[k].parameters.primary);
    boundary = std::max(boundary, b.fold_degree);
  }
  b.margin = degree - boundary;
  return b;
}

}  // namespace

CoexistenceMargin coexistenceMargin(const AnalysisCase& c) {
  const DriveModel m = caseOperatingPoint(c).model;
  CoexistenceMargin out;
  out.coupling = dampingBoundary(c, "coupling_damping_degree", m.drive().coupling_damping_degree);
  out.guidance = dampingBoundary(c, "guidance_damping_degree", m.drive().guidance_damping_degree);
  // A degree without a Hopf point says nothing about the boundary when the regime is unstable
  // for another reason (the other degree too small): its -1 would make the margin jump, so the
  // margin is the other's then; -1 only when neither has a Hopf point and the regime is unstable.
  const bool coupling_has = out.coupling.hopf_degree >= 0, guidance_has = out.guidance.hopf_degree >= 0;
  if (coupling_has != guidance_has && (out.coupling.margin == -1.0 || out.guidance.margin == -1.0))
    out.margin = coupling_has ? out.coupling.margin : out.guidance.margin;
  else
    out.margin = std::min(out.coupling.margin, out.guidance.margin);
  return out;
}

}  // namespace wheelset
