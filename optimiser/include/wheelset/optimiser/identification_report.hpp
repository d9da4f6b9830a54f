#pragma once
// A parameter identification as a report: what `wheelset identify` prints and writes, run locally
// or as a server job (StartAnalysis "identify"). The measurements travel as text, so the server
// reads no files.

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/analysis_options.hpp"
#include "wheelset/case/analysis_report.hpp"
#include "wheelset/optimiser/identification.hpp"

namespace wheelset::optimiser {

inline constexpr const char* kIdentifyAnalysis = "identify";
/// Bound on one measurement text: 4 MiB holds some 80 000 FRF lines with phase and sigmas, and
/// leaves room in the server's 16 MiB message limit.
inline constexpr std::size_t kMaxMeasurementTextBytes = 4u << 20;

/// A measurement file's kind (identify --help), where it came from and its CSV text.
struct MeasurementText {
  std::string kind, origin, text;
};

/// A measurement file read as text (ValidationError naming "measurement KIND" and the path when
/// it cannot be read); origin = path.
MeasurementText readMeasurementText(const std::string& kind, const std::string& path);

/// The progress of a fit, labelled ("" for identify, "stage <name>" for calibrate); returning
/// false cancels the fit at that iteration (Ceres' iteration callback).
using FitMonitor = std::function<bool(const std::string& label, const FitProgress&)>;

/// free (comma-separated KEY[=LO:HI]; required), loss (none|huber|cauchy), loss-scale,
/// max-iterations, sigma-rel (for files without sigma_rel), fd-step.
const std::set<std::string>& identifyOptionNames();

/// Fits options.free to `data` from `base`. Summary: identificationJson(r) with "measurements"
/// [{kind, file, description, residuals}], "out" and "residual_table" (null until a front-end
/// writes them). Table "residuals" (-> /residual_table): measurement, quantity, frequency_hz,
/// speed_m_s, measured, model, residual. File "fitted_parameters.csv" (-> /out): the fitted
/// parameter file. threads 0: all cores.
AnalysisReport identificationReport(const AnalysisCase& base, const std::vector<MeasurementText>& data,
                                    const AnalysisOptions& options, int threads = 0, const FitMonitor& monitor = {});

/// The checks of identificationReport that need no fit (options, measurement files, each free
/// parameter resolved against `base`: a known key, its bounds, its start inside them):
/// ValidationError naming the option or file, as the report would.
void validateIdentification(const AnalysisCase& base, const std::vector<MeasurementText>& data,
                            const AnalysisOptions& options);

/// A finite number, or null.
nlohmann::json finiteOrNull(double v);
/// status, message, parameters {name: {value, std, identifiable, start, lower, upper, log_scale,
/// at_bound}}, correlation {names, matrix}, residuals, cost, initial_cost, cost_history,
/// iterations, evaluations, seconds, singular_values, derived, case (the fitted case).
nlohmann::json identificationJson(const IdentificationResult& r);
/// The residual table of a fit (numbers in the shortest form that reads back exactly).
ReportTable residualTable(const IdentificationResult& r, const std::string& name, const std::string& json_pointer);
/// The fit succeeded well enough to report its parameters (converged or at max iterations).
bool usable(FitStatus s);

}  // namespace wheelset::optimiser
