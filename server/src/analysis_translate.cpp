#include "analysis_translate.hpp"

#include <cmath>

#include "translate.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::server {

AnalysisSpec toAnalysis(const v1::AnalysisRequest& r, AnalysisKind kind, const std::string& prefix) {
  AnalysisSpec s;
  s.kind = kind;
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
  s.options.requireKnown(analysisOptionNames(kind));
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

AnalysisSpec toAnalysis(const v1::StartAnalysisRequest& r) {
  const AnalysisKind kind = parseAnalysisKind(r.analysis(), "analysis");
  return toAnalysis(r.request(), kind, "request.");
}

}  // namespace wheelset::server
