// Output pieces shared by identify and calibrate (identification_output.hpp).
#include "identification_output.hpp"

#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string fitProgressText(const ProgressLine& progress, const std::string& label, int iteration, double cost,
                            int evaluations) {
  const double s = progress.elapsedSeconds();
  return (label.empty() ? "" : label + "  ") + "iteration " + std::to_string(iteration) + "  cost " + formatValue(cost) +
         "  evaluations " + std::to_string(evaluations) + "  (" +
         std::to_string(static_cast<int>(s > 0 ? evaluations / s : 0)) + " evaluations/s)";
}

std::function<bool(const optimiser::FitProgress&)> fitProgressCallback(ProgressLine& progress, const std::string& label) {
  return [&progress, label](const optimiser::FitProgress& p) {
    progress.update(fitProgressText(progress, label, p.iteration, p.cost, p.evaluations));
    return true;
  };
}

nlohmann::json identificationJson(const optimiser::IdentificationResult& r) {
  nlohmann::json params = nlohmann::json::object();
  nlohmann::json names = nlohmann::json::array();
  for (const auto& p : r.parameters) {
    names.push_back(p.name);
    params[p.name] = {{"value", p.value},         {"std", finiteOrNull(p.std_dev)}, {"identifiable", p.identifiable},
                      {"start", p.start},         {"lower", finiteOrNull(p.lower)}, {"upper", finiteOrNull(p.upper)},
                      {"log_scale", p.log_scale}, {"at_bound", p.at_bound}};
  }
  nlohmann::json corr = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index k = 0; k < r.correlation.cols(); ++k) row.push_back(finiteOrNull(r.correlation(i, k)));
    corr.push_back(row);
  }
  nlohmann::json res = nlohmann::json::array();
  for (const auto& row : r.residuals)
    res.push_back({{"measurement", row.measurement}, {"quantity", row.quantity},
                   {"frequency_hz", finiteOrNull(row.frequency_hz)}, {"speed_m_s", finiteOrNull(row.speed_m_s)},
                   {"measured", row.measured}, {"model", row.model}, {"residual", row.residual}});
  return {{"status", toString(r.status)},
          {"message", r.message},
          {"parameters", params},
          {"correlation", {{"names", names}, {"matrix", corr}}},
          {"residuals", res},
          {"cost", r.cost},
          {"initial_cost", finiteOrNull(r.initial_cost)},
          {"cost_history", r.cost_history},
          {"iterations", r.iterations},
          {"evaluations", r.evaluations},
          {"seconds", r.seconds},
          {"singular_values", r.singular_values},
          {"derived", r.derived},
          {"case", r.fitted_case.toJson()}};
}

void printIdentificationSummary(std::ostream& out, const optimiser::IdentificationResult& r, const std::string& indent) {
  out << indent << "identification: " << toString(r.status) << (r.message.empty() ? "" : " (" + r.message + ")")
      << ", cost " << r.initial_cost << " -> " << r.cost << ", " << r.iterations << " iterations, " << r.evaluations
      << " evaluations, " << r.seconds << " s\n";
  for (const auto& p : r.parameters)
    out << indent << "  " << p.name << " = " << p.value << " +- " << p.std_dev << (p.identifiable ? "" : "  (not identifiable)")
        << (p.at_bound ? "  (at a bound)" : "") << '\n';
}

}  // namespace wheelset::cli
