#include "analysis_translate.hpp"

#include <algorithm>
#include <cmath>

#include "translate.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/optimiser/calibration_report.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

namespace {

const std::set<std::string>& optionNames(const std::string& optimiser_analysis, AnalysisKind kind) {
  if (optimiser_analysis == optimiser::kHopfAnalysis) return optimiser::hopfOptionNames();
  if (optimiser_analysis == optimiser::kIdentifyAnalysis) return optimiser::identifyOptionNames();
  if (optimiser_analysis == optimiser::kCalibrateAnalysis) return optimiser::calibrateOptionNames();
  return analysisOptionNames(kind);
}

std::string boundedName(const std::string& field, const std::string& text) {
  if (text.size() > kMaxMeasurementNameLength)
    throw ValidationError(field, std::to_string(text.size()) + " characters",
                          "at most " + std::to_string(kMaxMeasurementNameLength) + " characters");
  return text;
}

// identify's measurement files; none for any other analysis.
std::vector<optimiser::MeasurementText> toMeasurements(const v1::AnalysisRequest& r, bool identify,
                                                       const std::string& prefix) {
  const std::string field = prefix + "measurements";
  if (!identify) {
    if (r.measurements_size() > 0)
      throw ValidationError(field, std::to_string(r.measurements_size()) + " files",
                            "only the identify analysis takes measurements");
    return {};
  }
  if (r.measurements_size() == 0) throw ValidationError(field, "(missing)", "at least one measurement file");
  if (r.measurements_size() > kMaxMeasurements)
    throw ValidationError(field, std::to_string(r.measurements_size()) + " files",
                          "at most " + std::to_string(kMaxMeasurements) + " files");
  std::vector<optimiser::MeasurementText> out;
  for (int i = 0; i < r.measurements_size(); ++i) {
    const v1::MeasurementFile& m = r.measurements(i);
    const std::string at = field + "[" + std::to_string(i) + "]";
    if (m.kind().empty()) throw ValidationError(at + ".kind", "(missing)", "a measurement kind (identify --help)");
    if (m.text().size() > optimiser::kMaxMeasurementTextBytes)
      throw ValidationError(at + ".text", std::to_string(m.text().size()) + " bytes",
                            "at most " + std::to_string(optimiser::kMaxMeasurementTextBytes) + " bytes");
    // The kind is checked (and named by its origin) when the file is parsed.
    out.push_back({boundedName(at + ".kind", m.kind()),
                   m.origin().empty() ? at : boundedName(at + ".origin", m.origin()), m.text()});
  }
  return out;
}

AnalysisSpec toSpec(const v1::AnalysisRequest& r, AnalysisKind kind, const std::string& optimiser_analysis,
                    const std::string& prefix) {
  AnalysisSpec s;
  s.kind = kind;
  s.optimiser_analysis = optimiser_analysis;
  if (optimiser_analysis == optimiser::kCalibrateAnalysis && r.has_case_())
    throw ValidationError(prefix + "case", "(set)", "calibrate starts from the embedded reference set: no case");
  s.analysis_case = toCase(r.case_(), AnalysisCase{}, prefix + "case");
  s.measurements = toMeasurements(r, optimiser_analysis == optimiser::kIdentifyAnalysis, prefix);
  const std::string options_field = prefix + "options";
  if (r.options_size() > kMaxAnalysisOptions)
    throw ValidationError(options_field, std::to_string(r.options_size()) + " options",
                          "at most " + std::to_string(kMaxAnalysisOptions) + " options");
  std::map<std::string, std::string> values;
  for (const auto& [name, text] : r.options()) {
    if (text.size() > kMaxOptionTextLength)
      throw ValidationError(options_field + "." + name, std::to_string(text.size()) + " characters",
                            "at most " + std::to_string(kMaxOptionTextLength) + " characters");
    values[name] = text;
  }
  s.options = AnalysisOptions(std::move(values), options_field + ".");
  s.options.requireKnown(optionNames(optimiser_analysis, kind));
  // Bounds that keep a report inside the message-size limit (the library allows more locally).
  if (s.options.has("points")) {
    const int points = s.options.integer("points", 0);
    require(points <= kMaxReportGridPoints, s.options.field("points"), points,
            s.options.field("points") + " <= " + std::to_string(kMaxReportGridPoints) + " (the report's size limit)");
  }
  // What needs no model is checked here, so that a bad file is refused before a job starts.
  // Their case fields named by the case's place in the request.
  namingAsTyped(
      [&] {
        if (optimiser_analysis == optimiser::kIdentifyAnalysis)
          optimiser::validateIdentification(s.analysis_case, s.measurements, s.options);
        if (optimiser_analysis == optimiser::kHopfAnalysis) optimiser::validateHopf(s.analysis_case, s.options);
      },
      {{"case.", prefix + "case."}});
  if (optimiser_analysis == optimiser::kCalibrateAnalysis) optimiser::validateCalibration(s.options);
  if (optimiser_analysis.empty() && kind == AnalysisKind::kFreeMotion) {
    const double duration = s.options.number("duration", FreeMotionOptions{}.duration_s);
    const double samples = duration * FreeMotionOptions{}.output_rate_hz;
    require(samples <= kMaxReportSeriesSamples, s.options.field("duration"), duration,
            s.options.field("duration") + " <= " + formatValue(kMaxReportSeriesSamples / FreeMotionOptions{}.output_rate_hz) +
                " s (the report's size limit)");
  }
  if (optimiser_analysis.empty() && kind == AnalysisKind::kMotor) {
    // One row per rotor speed per supply frequency; with either at its default the library's own
    // bounds on the other keep the table below the limit (the library checks each value).
    if (s.options.has("supply-frequency") && s.options.has("points")) {
      const std::string list = s.options.text("supply-frequency", "");
      const double rows = (1.0 + static_cast<double>(std::count(list.begin(), list.end(), ','))) *
                          s.options.integer("points", 0);
      require(rows <= kMaxReportMotorRows, s.options.field("points"), s.options.integer("points", 0),
              s.options.field("points") + " x supply frequencies <= " + formatValue(kMaxReportMotorRows) +
                  " rows (the report's size limit)");
    }
  }
  if (optimiser_analysis.empty() && kind == AnalysisKind::kForces) {
    const double samples = s.options.number("duration", 5.0) * s.options.number("sample-rate", 10000.0);
    require(std::isfinite(samples) && samples <= kMaxReportSeriesSamples, s.options.field("duration"), samples,
            "duration x sample-rate <= " + formatValue(kMaxReportSeriesSamples) + " samples (the report's size limit)");
  }
  return s;
}

}  // namespace

AnalysisSpec toAnalysis(const v1::AnalysisRequest& r, AnalysisKind kind, const std::string& prefix) {
  return toSpec(r, kind, "", prefix);
}

AnalysisSpec toAnalysis(const v1::StartAnalysisRequest& r) {
  for (const char* name : {optimiser::kHopfAnalysis, optimiser::kIdentifyAnalysis, optimiser::kCalibrateAnalysis})
    if (r.analysis() == name) return toSpec(r.request(), AnalysisKind::kModes, name, "request.");
  try {
    return toSpec(r.request(), parseAnalysisKind(r.analysis(), "analysis"), "", "request.");
  } catch (const ValidationError& e) {
    if (e.field() != "analysis") throw;
    throw ValidationError("analysis", e.value(),
                          e.rule() + ", " + optimiser::kHopfAnalysis + ", " + optimiser::kIdentifyAnalysis + ", " +
                              optimiser::kCalibrateAnalysis);
  }
}

}  // namespace wheelset::server
