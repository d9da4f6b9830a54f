#pragma once
// Conversions between the library's types and their wheelset.v1 messages, in the directions the
// clients need (the server's request translation is server/src/translate.hpp). A report
// survives the round trip exactly: doubles travel as doubles, the summary as its JSON text.

#include <string>

#include "wheelset/case/analysis_case.hpp"
#include "wheelset/case/analysis_options.hpp"
#include "wheelset/case/analysis_report.hpp"
#include "wheelset/v1/wheelset.pb.h"

namespace wheelset::proto {

void toMessage(const AnalysisReport& r, const std::string& model_version, v1::AnalysisReport* out);
AnalysisReport fromMessage(const v1::AnalysisReport& m);

/// The case as a message: every field set. A parameter file becomes overrides of every key it
/// holds (the server reads no files); a roughness file cannot travel (ValidationError).
v1::AnalysisCase toMessage(const AnalysisCase& c);

/// The request of an analysis: its case and options (text by name).
v1::AnalysisRequest toRequest(const AnalysisCase& c, const AnalysisOptions& options);

}  // namespace wheelset::proto
