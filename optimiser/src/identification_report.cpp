#include "wheelset/optimiser/identification_report.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/parameter_writer.hpp"

namespace wheelset::optimiser {

namespace {

RobustLoss parseLoss(const AnalysisOptions& o) {
  const std::string s = o.text("loss", "none");
  if (s == "none") return RobustLoss::kNone;
  if (s == "huber") return RobustLoss::kHuber;
  if (s == "cauchy") return RobustLoss::kCauchy;
  throw ValidationError(o.field("loss"), "'" + s + "'", o.field("loss") + " is none, huber or cauchy");
}

std::vector<FreeParameter> parseFreeList(const AnalysisOptions& o) {
  if (!o.has("free")) throw ValidationError(o.field("free"), "(missing)", "at least one " + o.field("free") + " KEY[=LO:HI]");
  std::vector<FreeParameter> out;
  std::stringstream ss(o.text("free", ""));
  for (std::string item; std::getline(ss, item, ',');) out.push_back(parseFreeParameter(item, o.field("free")));
  if (out.empty()) throw ValidationError(o.field("free"), "''", "at least one " + o.field("free") + " KEY[=LO:HI]");
  return out;
}

std::string cell(double v) { return std::isnan(v) ? std::string() : formatValue(v); }

}  // namespace

MeasurementText readMeasurementText(const std::string& kind, const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ValidationError("measurement " + kind, "'" + path + "'", "the file exists and is readable");
  std::stringstream ss;
  ss << f.rdbuf();
  return {kind, path, ss.str()};
}

bool usable(FitStatus s) { return s == FitStatus::kConverged || s == FitStatus::kMaxIterations; }

const std::set<std::string>& identifyOptionNames() {
  static const std::set<std::string> names = {"free", "loss", "loss-scale", "max-iterations", "sigma-rel", "fd-step"};
  return names;
}

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json identificationJson(const IdentificationResult& r) {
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

ReportTable residualTable(const IdentificationResult& r, const std::string& name, const std::string& json_pointer) {
  ReportTable t{name, json_pointer, {}, {}};
  const char* headers[] = {"measurement", "quantity", "frequency_hz", "speed_m_s", "measured", "model", "residual"};
  for (const char* h : headers) t.columns.push_back({h, {}, {}});
  for (const ResidualRow& row : r.residuals) {
    const std::string cells[] = {row.measurement,    row.quantity,      cell(row.frequency_hz), cell(row.speed_m_s),
                                 cell(row.measured), cell(row.model),   cell(row.residual)};
    for (std::size_t c = 0; c < t.columns.size(); ++c) t.columns[c].text.push_back(cells[c]);
  }
  return t;
}

namespace {

struct IdentificationInput {
  IdentificationOptions options;
  std::vector<FreeParameter> free;
  std::vector<Measurement> measurements;
};

IdentificationInput parseInput(const std::vector<MeasurementText>& data, const AnalysisOptions& o, int threads) {
  o.requireKnown(identifyOptionNames());
  IdentificationInput in;
  IdentificationOptions& options = in.options;
  options.loss = parseLoss(o);
  options.loss_scale = o.number("loss-scale", options.loss_scale);
  options.threads = threads;
  options.max_iterations = o.integer("max-iterations", options.max_iterations);
  options.default_sigma_rel = o.number("sigma-rel", options.default_sigma_rel);
  if (o.has("fd-step")) options.fd_relative_step = o.number("fd-step", 0.0);
  // The library's rules (IdentificationOptions::validate), named as the front-end spells them.
  requirePositive(o.field("loss-scale"), options.loss_scale);
  require(options.max_iterations >= 1, o.field("max-iterations"), options.max_iterations, o.field("max-iterations") + " >= 1");
  requirePositive(o.field("sigma-rel"), options.default_sigma_rel);
  if (options.fd_relative_step) requireInOpenRange(o.field("fd-step"), *options.fd_relative_step, 0.0, 0.1);
  options.validate();
  in.free = parseFreeList(o);
  if (data.empty()) throw ValidationError("measurement", "(missing)", "at least one measurement KIND=FILE");
  for (const MeasurementText& m : data) {
    if (m.text.size() > kMaxMeasurementTextBytes)
      throw ValidationError("measurement " + m.origin, std::to_string(m.text.size()) + " bytes",
                            "at most " + std::to_string(kMaxMeasurementTextBytes) + " bytes");
    in.measurements.push_back(parseMeasurement(m.text, m.kind, m.origin, options.default_sigma_rel));
  }
  return in;
}

}  // namespace

void validateIdentification(const AnalysisCase& base, const std::vector<MeasurementText>& data,
                            const AnalysisOptions& options) {
  const IdentificationInput in = parseInput(data, options, 0);
  base.validate();
  validateFreeParameters(base, in.free);
}

AnalysisReport identificationReport(const AnalysisCase& base, const std::vector<MeasurementText>& data,
                                    const AnalysisOptions& o, int threads, const FitMonitor& monitor) {
  IdentificationInput in = parseInput(data, o, threads);
  if (monitor) in.options.progress = [&monitor](const FitProgress& p) { return monitor("", p); };
  const std::vector<Measurement>& measurements = in.measurements;
  const IdentificationResult r = identify(base, measurements, in.free, in.options);
  AnalysisReport report;
  report.analysis = kIdentifyAnalysis;
  report.summary = identificationJson(r);
  nlohmann::json meas = nlohmann::json::array();
  for (const auto& m : measurements)
    meas.push_back({{"kind", m.kind}, {"file", m.origin}, {"description", m.description}, {"residuals", m.residualCount()}});
  report.summary["measurements"] = meas;
  report.summary["out"] = nullptr;
  report.summary["residual_table"] = nullptr;
  report.tables.push_back(residualTable(r, "residuals", "/residual_table"));
  if (usable(r.status)) {
    std::vector<std::string> comments = {"Fitted by wheelset identify (status " + std::string(toString(r.status)) +
                                         ", cost " + formatValue(r.cost) + ") from:"};
    for (const auto& m : measurements) comments.push_back("  " + m.kind + "=" + m.origin);
    for (const auto& p : r.parameters)
      comments.push_back("  " + p.name + " = " + formatValue(p.value) + " +- " + formatValue(p.std_dev) +
                         (p.identifiable ? "" : " (not identifiable: kept at its start)"));
    report.files.push_back({"fitted_parameters.csv", "/out", formatParameterFile(r.fitted_table, comments, r.fitted_sources)});
  }
  return report;
}

}  // namespace wheelset::optimiser
