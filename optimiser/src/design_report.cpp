#include "wheelset/optimiser/design_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

// A step in the user's units for a quantity, to say what a unit of relaxation gains.
struct Step {
  double size;       // SI
  const char* text;  // "1 mm"
};

Step stepFor(const std::string& unit) {
  if (unit == "m") return {1e-3, "1 mm"};
  if (unit == "N/m") return {1e6, "1 MN/m"};
  if (unit == "1/s") return {1.0, "1 1/s"};
  if (unit == "Hz") return {1.0, "1 Hz"};
  if (unit == "N") return {1e3, "1 kN"};
  return {0.01, "0.01"};
}

// A variable's unit from its name's suffix (case fields carry theirs: guidance_stiffness_n_m).
std::string variableUnit(const std::string& name) {
  auto ends = [&](const char* s) {
    const std::string t(s);
    return name.size() > t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
  };
  if (ends("_n_m")) return "N/m";
  if (ends("_m")) return "m";
  if (ends("_hz")) return "Hz";
  if (ends("_s")) return "s";
  return "1";
}

// A feasible interval narrower than this fraction of the range: the constraints fix the value.
constexpr double kPinnedFraction = 0.01;

std::string fmt(double v, int digits = 4) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json pointJson(const DesignPoint& d) {
  return {{"variables", d.variables},
          {"objective", {{"linear", d.objective}, {"time", number(d.objective_time)}}},
          {"scenario_objectives", d.scenario_objectives}};
}

const char* aggregationName(Aggregation a) { return a == Aggregation::kWeightedMean ? "mean" : "worst"; }

}  // namespace

std::vector<std::string> designFindings(const DesignProblem& p, const DesignResult& r) {
  std::vector<std::string> out;
  const CaseOutputInfo& obj = info(p.objective);
  for (const auto& c : r.constraints) {
    if (!c.active) continue;
    const std::string unit = info(parseCaseOutput(c.output)).unit;
    const Step st = stepFor(unit);
    // Relaxing an upper bound raises it, a lower bound lowers it: the gain per relaxation step.
    const double gain = (c.active_bound == "upper" ? -c.sensitivity : c.sensitivity) * st.size;
    out.push_back("active constraint " + c.name + " (" + c.active_bound + " " + fmt(c.active_bound == "upper" ? c.upper : c.lower) +
                  " " + unit + "): " + st.text + " more allowed " + (gain >= 0 ? "lowers" : "raises") + " the " +
                  obj.name + " by " + fmt(std::abs(gain), 3) + " " + obj.unit);
  }
  for (const auto& v : r.variable_reports) {
    const std::string unit = variableUnit(v.name);
    const Step st = stepFor(unit);
    std::string s = v.name + " = " + fmt(v.value, 6) + " " + unit;
    if (!v.active_bound.empty()) {
      const double gain = (v.active_bound == "upper" ? -v.bound_sensitivity : v.bound_sensitivity) * st.size;
      s += ": on its " + v.active_bound + " bound; moving the bound " + st.text + (v.active_bound == "upper" ? " up" : " down") +
           " would " + (gain >= 0 ? "lower" : "raise") + " the objective by " + fmt(std::abs(gain), 3) + " " + obj.unit;
    }
    const double scale = r.optimum.objective != 0 ? std::abs(r.optimum.objective) : 1.0;
    const std::string feasible = "feasible from " + fmt(v.feasible_lower) + " (" + v.limited_below_by + ") to " +
                                 fmt(v.feasible_upper) + " " + unit + " (" + v.limited_above_by + "), the others held";
    s += v.active_bound.empty() ? ": " : "; ";
    if (v.flat) {
      s += "FLAT: the objective moves by only " + fmt(v.objective_variation, 3) + " " + obj.unit + " (" +
           fmt(100 * v.objective_variation / scale, 2) + " %) over its whole range, so the objective does not choose it; " +
           feasible;
      const bool pinned = v.feasible_upper - v.feasible_lower < kPinnedFraction * (v.upper - v.lower);
      s += pinned ? ": the constraints fix it" : ": any value there is as good, the reported one is arbitrary";
    } else {
      s += "the objective moves by " + fmt(v.objective_variation, 3) + " " + obj.unit + " (" +
           fmt(100 * v.objective_variation / scale, 2) + " %) over its whole range and by " +
           fmt(v.feasible_variation, 3) + " " + obj.unit + " where " + feasible;
    }
    out.push_back(s);
  }
  return out;
}

nlohmann::json designJson(const DesignProblem& p, const DesignResult& r) {
  nlohmann::json history = nlohmann::json::array();
  for (const auto& g : r.history)
    history.push_back({{"start", g.start}, {"iteration", g.iteration}, {"objective", g.objective},
                       {"infeasibility", g.infeasibility}, {"evaluations", g.evaluations}, {"x", g.x}});
  nlohmann::json scenarios = nlohmann::json::array();
  for (const auto& s : p.scenarios)
    scenarios.push_back({{"name", s.name}, {"weight", s.weight}, {"in_objective", s.in_objective},
                         {"case", s.analysis_case.toJson()}});
  nlohmann::json constraints = nlohmann::json::array();
  for (const auto& c : r.constraints)
    constraints.push_back({{"name", c.name}, {"output", c.output}, {"scenario", c.scenario}, {"lower", number(c.lower)},
                           {"upper", number(c.upper)}, {"value", c.value}, {"slack", c.slack},
                           {"reference_value", c.reference_value}, {"reference_slack", c.reference_slack},
                           {"active", c.active}, {"active_bound", c.active_bound}, {"sensitivity", c.sensitivity}});
  nlohmann::json variables = nlohmann::json::array();
  for (const auto& v : r.variable_reports)
    variables.push_back({{"name", v.name}, {"value", v.value}, {"lower", v.lower}, {"upper", v.upper},
                         {"active_bound", v.active_bound}, {"bound_sensitivity", v.bound_sensitivity},
                         {"gradient", v.gradient}, {"feasible_lower", v.feasible_lower},
                         {"feasible_upper", v.feasible_upper}, {"limited_below_by", v.limited_below_by},
                         {"limited_above_by", v.limited_above_by}, {"objective_variation", v.objective_variation},
                         {"feasible_variation", v.feasible_variation},
                         {"flat", v.flat}});
  nlohmann::json outputs = nlohmann::json::array();
  for (const auto& s : r.outputs)
    outputs.push_back({{"scenario", s.scenario}, {"optimum", s.optimum}, {"reference", s.reference},
                       {"optimum_errors", s.optimum_errors}, {"reference_errors", s.reference_errors}});
  const nlohmann::json opt = pointJson(r.optimum);
  return {{"status", std::string(toString(r.status))},
          {"message", r.message},
          {"objective_output", info(p.objective).name},
          {"aggregation", aggregationName(p.aggregation)},
          {"variables", opt["variables"]},
          {"objective", opt["objective"]},
          {"scenario_objectives", opt["scenario_objectives"]},
          {"reference", pointJson(r.reference)},
          {"evaluations", r.evaluations},
          {"iterations", r.iterations},
          {"scenarios", scenarios},
          {"constraints", constraints},
          {"variable_reports", variables},
          {"outputs", outputs},
          {"kkt_residual", number(r.kkt_residual)},
          {"findings", designFindings(p, r)},
          {"history", history}};
}

std::string designText(const DesignProblem& p, const DesignResult& r) {
  std::ostringstream o;
  char line[512];
  const std::string obj = info(p.objective).name;
  auto row = [&](const std::string& name, const std::string& a, const std::string& b, const std::string& c = "") {
    std::snprintf(line, sizeof line, "  %-44s %14s %14s %s\n", name.c_str(), a.c_str(), b.c_str(), c.c_str());
    o << line;
  };
  row("", "optimum", "reference");
  for (const auto& v : p.variables)
    row(v.name + " [" + fmt(v.lower) + ", " + fmt(v.upper) + "]", fmt(r.optimum.variables.at(v.name), 6),
        fmt(r.reference.variables.at(v.name), 6));
  row(obj + " (objective, linearised)", fmt(r.optimum.objective, 6), fmt(r.reference.objective, 6));
  if (!std::isnan(r.optimum.objective_time))
    row(obj + " (time domain re-check)", fmt(r.optimum.objective_time, 6), fmt(r.reference.objective_time, 6));
  if (!r.constraints.empty()) {
    o << "constraints (slack >= 0: satisfied):\n";
    for (const auto& c : r.constraints) {
      const std::string bound = std::isfinite(c.upper) ? "<= " + fmt(c.upper) : ">= " + fmt(c.lower);
      row(c.name + " " + bound, fmt(c.value) + (c.active ? " *" : ""), fmt(c.reference_value),
          "slack " + fmt(c.slack, 3) + " (reference " + fmt(c.reference_slack, 3) + ")" + (c.active ? ", active" : ""));
    }
  }
  o << "findings:\n";
  for (const auto& f : designFindings(p, r)) o << "  - " << f << '\n';
  if (!std::isnan(r.kkt_residual))
    o << "  (the active set explains the objective's gradient to " << fmt(100 * r.kkt_residual, 2)
      << " % of the optimum over each variable's range)\n";
  for (const auto& s : r.outputs) {
    o << "outputs at " << s.scenario << ":\n";
    row("", "optimum", "reference", "change");
    for (const auto& i : caseOutputs()) {
      const auto a = s.optimum.find(i.name), b = s.reference.find(i.name);
      if (a == s.optimum.end() && b == s.reference.end() && !s.optimum_errors.count(i.name)) continue;
      const double va = a == s.optimum.end() ? NAN : a->second, vb = b == s.reference.end() ? NAN : b->second;
      const std::string change = std::isfinite(va) && std::isfinite(vb) && vb != 0 ? fmt(100 * (va - vb) / std::abs(vb), 3) + " %" : "";
      row(std::string(i.name) + " [" + i.unit + "]", fmt(va, 6), fmt(vb, 6), change);
    }
  }
  return o.str();
}

}  // namespace wheelset::optimiser
