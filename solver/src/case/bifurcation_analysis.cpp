// The bifurcation diagram of a case's drive (case/bifurcation.hpp): the report behind
// `wheelset bifurcation` and the server's bifurcation job. The stationary regime continued in
// one case field or parameter key with its Hopf points and folds, the limit cycles born at the
// Hopf points (and the one a free-motion simulation reaches, when asked), and with a second
// parameter the Hopf and fold-of-cycles curves in the plane of the two.
#include <algorithm>
#include <climits>
#include <cmath>
#include <complex>

#include "analyses_internal.hpp"
#include "wheelset/case/bifurcation.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/continuation/drive_system.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::analyses {

namespace {

using continuation::BranchEnd;
using continuation::Cycle;
using continuation::CycleEvent;
using continuation::DriveSystem;
using continuation::EquilibriumEvent;
using continuation::EquilibriumPoint;

constexpr double kTwoPi = 6.283185307179586;

// The outputs reported per equilibrium and, as amplitudes, per cycle (DriveSystem's indices).
struct OutputColumn {
  int index;
  const char* name;  // the equilibrium table's column; the cycle table's is <name>_amplitude...
  const char* amplitude_name;
};
constexpr OutputColumn kEquilibriumOutputs[] = {
    {DriveSystem::kTractionForce, "traction_force_n", "traction_force_amplitude_n"},
    {DriveSystem::kCouplingTorque, "coupling_torque_nm", "coupling_torque_amplitude_nm"},
    {DriveSystem::kCreepage1, "creepage_wheel1", "creepage_wheel1_amplitude"},
};
constexpr OutputColumn kCycleOutputs[] = {
    {DriveSystem::kTractionForce, "traction_force_n", "traction_force_amplitude_n"},
    {DriveSystem::kCouplingTorque, "coupling_torque_nm", "coupling_torque_amplitude_nm"},
    {DriveSystem::kCreepage1, "creepage_wheel1", "creepage_wheel1_amplitude"},
    {DriveSystem::kRebound, "rebound_m", "rebound_amplitude_m"},
    {DriveSystem::kWheelTwist, "wheel_twist_rad", "wheel_twist_amplitude_rad"},
};

double at(const continuation::Vector& v, int k) { return k >= 0 && k < v.size() ? v[k] : std::nan(""); }

// JSON has no NaN: an absent value is null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string equilibriumEventName(EquilibriumEvent e) {
  switch (e) {
    case EquilibriumEvent::kNone: return "";
    case EquilibriumEvent::kHopf: return "Hopf";
    case EquilibriumEvent::kFold: return "fold";
  }
  return "";
}

std::string cycleEventName(CycleEvent e) {
  switch (e) {
    case CycleEvent::kNone: return "";
    case CycleEvent::kFold: return "fold";
    case CycleEvent::kPeriodDoubling: return "period doubling";
    case CycleEvent::kNeimarkSacker: return "Neimark-Sacker";
    case CycleEvent::kHopf: return "Hopf";  // the zero-amplitude cycle at a Hopf point (a branch's first or last)
  }
  return "";
}

std::string endName(BranchEnd e) {
  switch (e) {
    case BranchEnd::kParameterBound: return "parameter bound";
    case BranchEnd::kMaxPoints: return "max points";
    case BranchEnd::kStepTooSmall: return "step too small";
    case BranchEnd::kClosed: return "closed";
    case BranchEnd::kAtEquilibrium: return "at equilibrium";
  }
  return continuation::toString(e);
}

// The eigenvalue with the largest real part (the list is sorted by decreasing real part).
std::complex<double> leading(const EquilibriumPoint& p) {
  return p.eigenvalues.empty() ? std::complex<double>(std::nan(""), 0.0) : p.eigenvalues.front();
}

// The largest non-trivial Floquet multiplier (the list is sorted by decreasing modulus).
std::complex<double> largestNonTrivial(const Cycle& c) {
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    if (k != c.trivial_index) return c.multipliers[k];
  return {std::nan(""), 0.0};
}

nlohmann::json multipliersJson(const Cycle& c) {
  nlohmann::json list = nlohmann::json::array();
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    list.push_back({{"re", c.multipliers[k].real()}, {"im", c.multipliers[k].imag()},
                    {"modulus", std::abs(c.multipliers[k])}, {"trivial", k == c.trivial_index}});
  return list;
}

nlohmann::json amplitudesJson(const Cycle& c) {
  nlohmann::json a = nlohmann::json::object();
  for (const OutputColumn& o : kCycleOutputs) a[o.amplitude_name] = number(at(c.output_amplitudes, o.index));
  return a;
}

std::string originName(int hopf_number) { return hopf_number > 0 ? "hopf " + std::to_string(hopf_number) : "simulation"; }

// "LO:HI" as two finite numbers, named <field> LO and <field> HI.
std::pair<double, double> parseRange(const AnalysisOptions& o, const std::string& name) {
  const std::string field = o.field(name), text = o.text(name, "");
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || text.find(':', colon + 1) != std::string::npos)
    throw ValidationError(field, "'" + text + "'", field + " is LO:HI (two numbers in the second parameter's unit)");
  return {parseNumber(text.substr(0, colon), field + " LO"), parseNumber(text.substr(colon + 1), field + " HI")};
}

// The case with `name` set to `value` must be a valid case (e.g. a damping degree in [0, 0.99]):
// else a ValidationError naming `option`, the value and the case's rule.
void requireSettable(const AnalysisCase& c, const std::string& name, double value, const std::string& option) {
  AnalysisCase probe = c;
  try {
    probe.set(name, value);
    probe.validate();
    // A parameter key's own rules (e.g. a stiffness > 0) are the models' (about a millisecond).
    const ParameterTable t = parameterTable(probe);
    (void)caseDriveBase(probe, t, caseWheelset(probe, t));
  } catch (const ValidationError& e) {
    throw ValidationError(option, formatValue(value), option + " sets " + name + ": " + e.rule());
  }
}

// The parameter's name must be a numeric case field or a parameter-file key.
void requireParameterName(const AnalysisCase& c, const std::string& name, const std::string& option) {
  if (name.empty()) throw ValidationError(option, "''", option + " names a numeric case field or a parameter-file key");
  if (name == "seed")
    throw ValidationError(option, "'seed'", option + " is a continuous quantity (seed is a whole number)");
  AnalysisCase probe = c;
  try {
    probe.set(name, 0.0);  // only the name is checked here; the values are requireSettable's
  } catch (const ValidationError& e) {
    if (e.field() != name) throw;  // not the name's fault (e.g. an unreadable --params file)
    std::string list;
    for (const std::string& f : AnalysisCase::numericFields()) list += (list.empty() ? "" : ", ") + f;
    throw ValidationError(option, "'" + name + "'",
                          option + " names a numeric case field (" + list + ") or a key of the parameter set (`wheelset params`)");
  }
}

}  // namespace

BifurcationRequest bifurcationRequest(const AnalysisCase& c, const AnalysisOptions& o) {
  BifurcationRequest r;
  const auto need = [&](const char* name, const char* what) {
    if (!o.has(name)) throw ValidationError(o.field(name), "(missing)", o.field(name) + " is required: " + what);
  };
  need("parameter", "the case field or parameter key continued (e.g. coupling_damping_degree)");
  need("from", "the parameter's value where the branch starts");
  need("to", "the parameter's value towards which the branch runs");
  r.parameter = o.text("parameter", "");
  requireParameterName(c, r.parameter, o.field("parameter"));
  r.from = o.number("from", 0.0);
  r.to = o.number("to", 0.0);
  require(r.from != r.to, o.field("to"), r.to, o.field("to") + " != " + o.field("from") + " (a range to continue over)");
  requireSettable(c, r.parameter, r.from, o.field("from"));
  requireSettable(c, r.parameter, r.to, o.field("to"));

  if (o.has("second") != o.has("second-range")) {
    const std::string given = o.has("second") ? "second" : "second-range", missing = o.has("second") ? "second-range" : "second";
    throw ValidationError(o.field(missing), "(missing)",
                          o.field(given) + " needs " + o.field(missing) + " (the second parameter NAME and its range LO:HI)");
  }
  if (o.has("second")) {
    r.second = o.text("second", "");
    requireParameterName(c, r.second, o.field("second"));
    if (r.second == r.parameter)
      throw ValidationError(o.field("second"), "'" + r.second + "'", o.field("second") + " differs from " + o.field("parameter"));
    const auto [lo, hi] = parseRange(o, "second-range");
    require(lo != hi, o.field("second-range"), hi, o.field("second-range") + " HI != LO");
    r.second_from = lo;
    r.second_to = hi;
    requireSettable(c, r.second, lo, o.field("second-range") + " LO");
    requireSettable(c, r.second, hi, o.field("second-range") + " HI");
  }
  if (o.has("perturbation")) {
    const double p = o.number("perturbation", 0.0);
    require(p > 0 && p <= kBifurcationMaxPerturbation, o.field("perturbation"), p,
            "0 < " + o.field("perturbation") + " <= " + formatValue(kBifurcationMaxPerturbation) +
                " (relative to the regime's rebound and twists)");
    r.simulation_perturbation = p;
  }
  const int points = o.integer("points", kBifurcationDefaultPoints);
  require(points >= kBifurcationMinPoints && points <= kBifurcationMaxPoints, o.field("points"), points,
          std::to_string(kBifurcationMinPoints) + " <= " + o.field("points") + " <= " + std::to_string(kBifurcationMaxPoints) +
              " (points per branch)");
  r.equilibria.max_points = points;
  r.cycles.max_points = points;
  r.shooting.segments = o.integer("segments", r.shooting.segments);
  require(r.shooting.segments >= 1 && r.shooting.segments <= kBifurcationMaxSegments, o.field("segments"),
          r.shooting.segments, "1 <= " + o.field("segments") + " <= " + std::to_string(kBifurcationMaxSegments));
  r.shooting.steps_per_period = o.integer("steps-per-period", r.shooting.steps_per_period);
  require(r.shooting.steps_per_period <= kBifurcationMaxStepsPerPeriod, o.field("steps-per-period"),
          r.shooting.steps_per_period,
          o.field("steps-per-period") + " <= " + std::to_string(kBifurcationMaxStepsPerPeriod));
  const int m = r.shooting.segments, n = r.shooting.steps_per_period;
  require(n == 0 || (n % m == 0 && n >= 8 * m), o.field("steps-per-period"), n,
          o.field("steps-per-period") + " is 0 (automatic) or a multiple of " + o.field("segments") + " (" +
              std::to_string(m) + ") and at least 8 x " + o.field("segments") + " (" + std::to_string(8 * m) + ")");
  // The shooting's own rules (>= 8 steps per segment, a multiple of the segments), then the
  // request's, named as typed.
  namingAsTyped([&] { r.shooting.validate("shooting"); },
                {{"shooting.steps_per_period", o.field("steps-per-period")}, {"shooting.segments", o.field("segments")}});
  namingAsTyped([&] { r.validate(); }, {{"bifurcation.second_from", o.field("second-range") + " LO"},
                                        {"bifurcation.second_to", o.field("second-range") + " HI"},
                                        {"bifurcation.simulation_perturbation", o.field("perturbation")},
                                        {"bifurcation.parameter", o.field("parameter")},
                                        {"bifurcation.second", o.field("second")},
                                        {"bifurcation.from", o.field("from")},
                                        {"bifurcation.to", o.field("to")},
                                        {"bifurcation.equilibria.max_points", o.field("points")},
                                        {"bifurcation.cycles.max_points", o.field("points")},
                                        {"bifurcation.shooting.steps_per_period", o.field("steps-per-period")},
                                        {"bifurcation.shooting.segments", o.field("segments")}});
  return r;
}

nlohmann::json bifurcationRequestJson(const BifurcationRequest& r) {
  nlohmann::json j = {{"parameter", r.parameter},
                      {"from", r.from},
                      {"to", r.to},
                      {"second", r.second.empty() ? nlohmann::json() : nlohmann::json(r.second)},
                      {"second_from", r.second.empty() ? nlohmann::json() : nlohmann::json(r.second_from)},
                      {"second_to", r.second.empty() ? nlohmann::json() : nlohmann::json(r.second_to)},
                      {"perturbation", r.simulation_perturbation ? nlohmann::json(*r.simulation_perturbation) : nlohmann::json()},
                      {"points", r.equilibria.max_points},
                      {"max_cycle_branches", r.max_cycle_branches},
                      {"segments", r.shooting.segments},
                      {"steps_per_period", r.shooting.steps_per_period}};
  return j;
}

AnalysisReport bifurcation(const AnalysisCase& c, const AnalysisOptions& o) {
  const BifurcationRequest request = bifurcationRequest(c, o);
  const BifurcationDiagram d = bifurcationDiagram(c, request);
  const std::string p1 = request.parameter, p2 = request.second;
  const std::string of = " of " + p1 + (p2.empty() ? "" : " (second parameter " + p2 + ")");

  // The equilibria, one row per point of the branch (its located special points included).
  ReportTable eq{"bifurcation_equilibria", "/equilibria_csv",
                 {"stationary regime continued in " + p1 + " from " + formatValue(request.from) + " towards " +
                      formatValue(request.to) + ": eigenvalues of the linearised drive (max_real_part_per_s and the "
                      "frequency Im / 2 pi of that eigenvalue), located Hopf points (first_lyapunov l1 < 0 supercritical, "
                      "> 0 subcritical) and folds",
                  "parameter = " + p1 + (p2.empty() ? "" : ", second = " + p2)},
                 {{"parameter", {}, {}}, {"second", {}, {}}, {"stable", {}, {}}, {"unstable", {}, {}},
                  {"max_real_part_per_s", {}, {}}, {"max_real_part_frequency_hz", {}, {}}, {"event", {}, {}},
                  {"first_lyapunov", {}, {}}}};
  for (const OutputColumn& out : kEquilibriumOutputs) eq.columns.push_back({out.name, {}, {}});
  nlohmann::json special = nlohmann::json::array();
  std::vector<int> hopf_number(d.equilibria.points.size(), 0);  // 1, 2, ... for the Hopf points in order
  int hopfs = 0, folds = 0;
  for (std::size_t k = 0; k < d.equilibria.points.size(); ++k) {
    const EquilibriumPoint& p = d.equilibria.points[k];
    const std::complex<double> lead = leading(p);
    const bool hopf = p.event == EquilibriumEvent::kHopf;
    eq.columns[0].values.push_back(p.parameters.primary);
    eq.columns[1].values.push_back(p.parameters.secondary);
    eq.columns[2].values.push_back(p.stable() ? 1.0 : 0.0);
    eq.columns[3].values.push_back(p.unstable);
    eq.columns[4].values.push_back(lead.real());
    eq.columns[5].values.push_back(std::abs(lead.imag()) / kTwoPi);
    eq.columns[6].text.push_back(equilibriumEventName(p.event));
    eq.columns[7].values.push_back(hopf ? p.first_lyapunov : std::nan(""));
    for (std::size_t m = 0; m < std::size(kEquilibriumOutputs); ++m)
      eq.columns[8 + m].values.push_back(at(p.outputs, kEquilibriumOutputs[m].index));
    if (p.event == EquilibriumEvent::kNone) continue;
    nlohmann::json s = {{"kind", hopf ? "Hopf" : "fold"}, {"branch", "equilibria"}, {"index", k},
                        {"parameter", p.parameters.primary}, {"second", p.parameters.secondary}};
    if (hopf) {
      hopf_number[k] = ++hopfs;
      s["number"] = hopfs;
      s["frequency_hz"] = p.hopf_frequency_rad_s / kTwoPi;
      s["first_lyapunov"] = number(p.first_lyapunov);
      s["criticality"] = p.first_lyapunov < 0 ? "supercritical" : p.first_lyapunov > 0 ? "subcritical" : "degenerate";
    } else {
      ++folds;
    }
    nlohmann::json outputs = nlohmann::json::object();
    for (const OutputColumn& out : kEquilibriumOutputs) outputs[out.name] = number(at(p.outputs, out.index));
    s["outputs"] = outputs;
    special.push_back(std::move(s));
  }

  // The cycles, one row per cycle of every branch.
  ReportTable cy{"bifurcation_cycles", "/cycles_csv",
                 {"limit cycles continued in " + p1 + " by multiple shooting (" + std::to_string(request.shooting.segments) +
                      " segments, " + std::to_string(request.shooting.steps_per_period) +
                      " RK4 steps per period): per branch (origin: the Hopf point it is born at, or the cycle a free-motion "
                      "simulation reaches), the period, the amplitudes (half peak-to-peak over the orbit), the largest "
                      "non-trivial Floquet multiplier's modulus, and located folds, period doublings and Neimark-Sacker points"},
                 {{"branch", {}, {}}, {"origin", {}, {}}, {"parameter", {}, {}}, {"second", {}, {}}, {"period_s", {}, {}},
                  {"frequency_hz", {}, {}}}};
  for (const OutputColumn& out : kCycleOutputs) cy.columns.push_back({out.amplitude_name, {}, {}});
  for (const char* name : {"max_multiplier_modulus", "unstable", "stable", "event"}) cy.columns.push_back({name, {}, {}});
  const std::size_t amp0 = 6, after = amp0 + std::size(kCycleOutputs);
  nlohmann::json branches = nlohmann::json::array();
  for (std::size_t b = 0; b < d.cycle_branches.size(); ++b) {
    const auto& cb = d.cycle_branches[b];
    const int number_of_hopf =
        cb.hopf_index >= 0 && cb.hopf_index < static_cast<int>(hopf_number.size()) ? hopf_number[cb.hopf_index] : 0;
    const std::string origin = cb.hopf_index >= 0 ? originName(std::max(1, number_of_hopf)) : originName(0);
    for (std::size_t k = 0; k < cb.branch.cycles.size(); ++k) {
      const Cycle& x = cb.branch.cycles[k];
      cy.columns[0].values.push_back(static_cast<double>(b));
      cy.columns[1].text.push_back(origin);
      cy.columns[2].values.push_back(x.parameters.primary);
      cy.columns[3].values.push_back(x.parameters.secondary);
      cy.columns[4].values.push_back(x.period_s);
      cy.columns[5].values.push_back(x.period_s > 0 ? 1.0 / x.period_s : std::nan(""));
      for (std::size_t m = 0; m < std::size(kCycleOutputs); ++m)
        cy.columns[amp0 + m].values.push_back(at(x.output_amplitudes, kCycleOutputs[m].index));
      cy.columns[after].values.push_back(std::abs(largestNonTrivial(x)));
      cy.columns[after + 1].values.push_back(x.unstable);
      cy.columns[after + 2].values.push_back(x.stable() ? 1.0 : 0.0);
      cy.columns[after + 3].text.push_back(cycleEventName(x.event));
      // A branch's zero-amplitude cycle at its Hopf point is the equilibria's special point already.
      if (x.event == CycleEvent::kNone || x.event == CycleEvent::kHopf) continue;
      special.push_back({{"kind", x.event == CycleEvent::kFold ? "fold of cycles" : cycleEventName(x.event)},
                         {"branch", b},
                         {"origin", origin},
                         {"index", k},
                         {"parameter", x.parameters.primary},
                         {"second", x.parameters.secondary},
                         {"period_s", x.period_s},
                         {"frequency_hz", x.period_s > 0 ? number(1.0 / x.period_s) : nlohmann::json()},
                         {"amplitudes", amplitudesJson(x)},
                         {"multipliers", multipliersJson(x)}});
    }
    nlohmann::json branch = {{"branch", b}, {"origin", origin}, {"points", cb.branch.cycles.size()},
                             {"end", endName(cb.branch.end)}};
    if (!cb.branch.cycles.empty()) {
      const Cycle& first = cb.branch.cycles.front();
      const Cycle& last = cb.branch.cycles.back();
      branch["first"] = {{"parameter", first.parameters.primary}, {"period_s", first.period_s}, {"stable", first.stable()},
                         {"amplitudes", amplitudesJson(first)}};
      branch["last"] = {{"parameter", last.parameters.primary}, {"period_s", last.period_s}, {"stable", last.stable()},
                        {"amplitudes", amplitudesJson(last)}};
    }
    branches.push_back(std::move(branch));
  }

  AnalysisReport r;
  r.tables.push_back(std::move(eq));
  r.tables.push_back(std::move(cy));

  // With a second parameter: the curves of Hopf points and of folds of cycles in (p1, p2).
  nlohmann::json curves = nlohmann::json::object();
  if (!p2.empty()) {
    ReportTable hc{"bifurcation_hopf_curve", "/hopf_curve_csv",
                   {"curves of Hopf points in (" + p1 + ", " + p2 + "), one per Hopf point of the equilibria continued in both",
                    "p1 = " + p1 + ", p2 = " + p2},
                   {{"curve", {}, {}}, {"p1", {}, {}}, {"p2", {}, {}}, {"frequency_hz", {}, {}}, {"first_lyapunov", {}, {}}}};
    ReportTable fc{"bifurcation_fold_curve", "/fold_curve_csv",
                   {"curves of folds of limit cycles in (" + p1 + ", " + p2 + "), one per fold of cycles continued in both; "
                    "between a Hopf curve and a fold curve a stable regime and a stable limit cycle coexist",
                    "p1 = " + p1 + ", p2 = " + p2},
                   {{"curve", {}, {}}, {"p1", {}, {}}, {"p2", {}, {}}, {"frequency_hz", {}, {}}, {"period_s", {}, {}}}};
    for (const OutputColumn& out : kCycleOutputs) fc.columns.push_back({out.amplitude_name, {}, {}});
    const auto fill = [&](ReportTable& t, const std::vector<continuation::TwoParameterCurve>& list, bool fold) {
      nlohmann::json ends = nlohmann::json::array();
      for (std::size_t k = 0; k < list.size(); ++k) {
        for (const continuation::CurvePoint& q : list[k].points) {
          t.columns[0].values.push_back(static_cast<double>(k));
          t.columns[1].values.push_back(q.parameters.primary);
          t.columns[2].values.push_back(q.parameters.secondary);
          t.columns[3].values.push_back(q.frequency_rad_s / kTwoPi);
          t.columns[4].values.push_back(fold ? q.period_s : q.first_lyapunov);
          if (fold)
            for (std::size_t m = 0; m < std::size(kCycleOutputs); ++m)
              t.columns[5 + m].values.push_back(at(q.output_amplitudes, kCycleOutputs[m].index));
        }
        nlohmann::json e = {{"curve", k}, {"points", list[k].points.size()}, {"end", endName(list[k].end)}};
        if (!list[k].points.empty()) {
          const auto [lo, hi] = std::minmax_element(list[k].points.begin(), list[k].points.end(), [](const auto& a, const auto& b) {
            return a.parameters.secondary < b.parameters.secondary;
          });
          e["second_min"] = lo->parameters.secondary;
          e["second_max"] = hi->parameters.secondary;
        }
        ends.push_back(std::move(e));
      }
      return ends;
    };
    curves["hopf"] = fill(hc, d.hopf_curves, false);
    curves["fold_of_cycles"] = fill(fc, d.fold_curves, true);
    r.tables.push_back(std::move(hc));
    r.tables.push_back(std::move(fc));
  }

  // The first Hopf point along the branch, the headline number (`wheelset hopf`'s hopf_point).
  nlohmann::json first_hopf;
  for (const auto& s : special)
    if (s["kind"] == "Hopf") {
      first_hopf = s;
      break;
    }
  r.summary = {{"case", c.toJson()},
               {"request", bifurcationRequestJson(request)},
               {"parameter", p1},
               {"second", p2.empty() ? nlohmann::json() : nlohmann::json(p2)},
               {"speed_m_s", d.speed_m_s},
               {"speed_kmh", d.speed_m_s * 3.6},
               {"equilibria", {{"points", d.equilibria.points.size()}, {"end", endName(d.equilibria.end)},
                               {"hopf_points", hopfs}, {"folds", folds}}},
               {"cycle_branches", branches},
               {"special_points", special},
               {"first_hopf", first_hopf}};
  if (!p2.empty()) r.summary["curves"] = curves;
  if (d.equilibria.end == BranchEnd::kStepTooSmall)
    r.warnings.push_back("the equilibrium branch" + of + " stopped early: the continuation's step became too small at " + p1 +
                         " = " + formatValue(d.equilibria.points.empty() ? request.from
                                                                          : d.equilibria.points.back().parameters.primary));
  for (const auto& b : branches)
    if (b["end"] == "step too small")
      r.warnings.push_back("the cycle branch " + std::to_string(b["branch"].get<int>()) + " (" +
                           b["origin"].get<std::string>() + ") stopped early: the continuation's step became too small");
  if (request.simulation_perturbation &&
      std::none_of(d.cycle_branches.begin(), d.cycle_branches.end(), [](const auto& b) { return b.hopf_index < 0; }))
    r.warnings.push_back("the free-motion simulation from the regime perturbed by " +
                         formatValue(*request.simulation_perturbation) + " at " + p1 + " = " + formatValue(request.from) +
                         " reached no limit cycle: no simulation branch");
  return r;
}

}  // namespace wheelset::analyses
