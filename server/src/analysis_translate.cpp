#include "analysis_translate.hpp"

#include <cmath>

#include "translate.hpp"
#include "wheelset/optimiser/hopf_report.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

namespace {

AnalysisSpec toSpec(const v1::AnalysisRequest& r, AnalysisKind kind, bool hopf, const std::string& prefix) {
  AnalysisSpec s;
  s.kind = kind;
  s.hopf = hopf;
  s.analysis_case = toCase(r.case_(), AnalysisCase{}, prefix + "case");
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
  s.options.requireKnown(hopf ? optimiser::hopfOptionNames() : analysisOptionNames(kind));
  // Bounds that keep a report inside the message-size limit (the library allows more locally).
  if (s.options.has("points")) {
    const int points = s.options.integer("points", 0);
    require(points <= kMaxReportGridPoints, s.options.field("points"), points,
            s.options.field("points") + " <= " + std::to_string(kMaxReportGridPoints) + " (the report's size limit)");
  }
  if (kind == AnalysisKind::kForces) {
    const double samples = s.options.number("duration", 5.0) * s.options.number("sample-rate", 10000.0);
    require(std::isfinite(samples) && samples <= kMaxReportSeriesSamples, s.options.field("duration"), samples,
            "duration x sample-rate <= " + formatValue(kMaxReportSeriesSamples) + " samples (the report's size limit)");
  }
  return s;
}

}  // namespace

AnalysisSpec toAnalysis(const v1::AnalysisRequest& r, AnalysisKind kind, const std::string& prefix) {
  return toSpec(r, kind, false, prefix);
}

AnalysisSpec toAnalysis(const v1::StartAnalysisRequest& r) {
  if (r.analysis() == optimiser::kHopfAnalysis) return toSpec(r.request(), AnalysisKind::kModes, true, "request.");
  try {
    return toSpec(r.request(), parseAnalysisKind(r.analysis(), "analysis"), false, "request.");
  } catch (const ValidationError& e) {
    if (e.field() != "analysis") throw;
    throw ValidationError("analysis", e.value(), e.rule() + ", " + optimiser::kHopfAnalysis);
  }
}

}  // namespace wheelset::server
