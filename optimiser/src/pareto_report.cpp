#include "wheelset/optimiser/pareto_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace wheelset::optimiser {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string withUnit(const std::string& output) {
  return output + " [" + info(parseCaseOutput(output)).unit + "]";
}

}  // namespace

nlohmann::json paretoJson(const ParetoSpec& spec, const ParetoResult& r) {
  nlohmann::json points = nlohmann::json::array();
  for (const auto& p : r.points)
    points.push_back({{"bound", number(p.bound)}, {"status", std::string(toString(p.status))}, {"message", p.message},
                      {"variables", p.variables}, {"objective", p.objective}, {"versus", p.versus},
                      {"dominated", p.dominated}});
  nlohmann::json scenarios = nlohmann::json::array();
  for (const auto& s : spec.problem.scenarios)
    scenarios.push_back({{"name", s.name}, {"in_objective", s.in_objective}, {"case", s.analysis_case.toJson()}});
  nlohmann::json variables = nlohmann::json::array();
  for (const auto& v : spec.problem.variables) variables.push_back({{"name", v.name}, {"lower", v.lower}, {"upper", v.upper}});
  return {{"objective", r.objective}, {"versus", r.versus}, {"versus_scenario", r.versus_scenario},
          {"monotone", r.monotone}, {"evaluations", r.evaluations}, {"points", points},
          {"variables", variables}, {"scenarios", scenarios}, {"csv", nullptr}};
}

ReportTable paretoTable(const ParetoSpec& spec, const ParetoResult& r) {
  ReportTable t;
  t.name = kParetoTable;
  t.json_pointer = "/csv";
  t.comments = {"Pareto front: min " + r.objective + " s.t. " + r.versus + " @ " + r.versus_scenario +
                " <= bound (epsilon constraint); first row: no bound on it, last: its minimum"};
  ReportColumn bound{"bound_" + r.versus, {}, {}}, a{withUnit(r.objective), {}, {}}, b{withUnit(r.versus), {}, {}};
  std::vector<ReportColumn> vars;
  for (const auto& v : spec.problem.variables) vars.push_back({v.name, {}, {}});
  ReportColumn status{"status", {}, {}}, dominated{"dominated", {}, {}};
  for (const auto& p : r.points) {
    bound.values.push_back(p.bound);
    a.values.push_back(p.objective);
    b.values.push_back(p.versus);
    for (std::size_t i = 0; i < vars.size(); ++i) vars[i].values.push_back(p.variables.count(vars[i].name) ? p.variables.at(vars[i].name) : NAN);
    status.text.push_back(std::string(toString(p.status)));
    dominated.text.push_back(p.dominated ? "yes" : "no");
  }
  t.columns = {bound, a, b};
  t.columns.insert(t.columns.end(), vars.begin(), vars.end());
  t.columns.push_back(status);
  t.columns.push_back(dominated);
  return t;
}

std::string paretoText(const ParetoSpec& spec, const ParetoResult& r) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "  %14s %18s %18s", ("bound " + r.versus).substr(0, 14).c_str(), r.objective.c_str(),
                r.versus.c_str());
  o << "Pareto front: min " << r.objective << " against " << r.versus << " @ " << r.versus_scenario << " ("
    << r.points.size() << " points, " << (r.monotone ? "monotone" : "NOT monotone") << ", " << r.evaluations
    << " case evaluations)\n" << line;
  for (const auto& v : spec.problem.variables) o << ' ' << v.name;
  o << '\n';
  for (const auto& p : r.points) {
    std::snprintf(line, sizeof line, "  %14.6g %18.6g %18.6g", p.bound, p.objective, p.versus);
    o << line;
    for (const auto& v : spec.problem.variables) {
      std::snprintf(line, sizeof line, " %.6g", p.variables.count(v.name) ? p.variables.at(v.name) : NAN);
      o << line;
    }
    o << "  " << toString(p.status) << (p.dominated ? " (dominated)" : "") << '\n';
  }
  return o.str();
}

}  // namespace wheelset::optimiser
