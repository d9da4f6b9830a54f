// Output pieces shared by identify and calibrate (identification_output.hpp).
#include "identification_output.hpp"

#include <sstream>

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

optimiser::FitMonitor fitMonitor(ProgressLine& progress) {
  return [&progress](const std::string& label, const optimiser::FitProgress& p) {
    const double s = progress.elapsedSeconds();
    progress.update((label.empty() ? "" : label + "  ") + "iteration " + std::to_string(p.iteration) + "  cost " +
                    formatValue(p.cost) + "  evaluations " + std::to_string(p.evaluations) + "  (" +
                    std::to_string(static_cast<int>(s > 0 ? p.evaluations / s : 0)) + " evaluations/s)");
    return true;
  };
}

namespace {
// A number of the JSON as the stream prints a double; null (a NaN or infinity) as "nan".
std::string number(const nlohmann::json& v) {
  std::ostringstream s;
  if (v.is_number()) s << v.get<double>();
  else s << "nan";
  return s.str();
}
}  // namespace

void printIdentificationSummary(std::ostream& out, const nlohmann::json& fit, const std::string& indent) {
  const std::string message = fit.value("message", "");
  out << indent << "identification: " << fit.value("status", "") << (message.empty() ? "" : " (" + message + ")")
      << ", cost " << number(fit["initial_cost"]) << " -> " << number(fit["cost"]) << ", " << fit.value("iterations", 0)
      << " iterations, " << fit.value("evaluations", 0) << " evaluations, " << number(fit["seconds"]) << " s\n";
  for (const auto& name : fit["correlation"]["names"]) {  // the fit's order
    const nlohmann::json& p = fit["parameters"][name.get<std::string>()];
    out << indent << "  " << name.get<std::string>() << " = " << number(p["value"]) << " +- " << number(p["std"])
        << (p.value("identifiable", false) ? "" : "  (not identifiable)") << (p.value("at_bound", false) ? "  (at a bound)" : "")
        << '\n';
  }
}

}  // namespace wheelset::cli
