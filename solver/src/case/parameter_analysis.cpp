// The parameter set a case resolves to (the `params` command): the reference set or the case's
// file, with its overrides, checked as the wheelset models read it.
#include <cmath>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset::analyses {

AnalysisReport parameters(const AnalysisCase& c, const AnalysisOptions&) {
  const ParameterTable t = parameterTable(c);
  WheelsetParameters::fromTable(t);  // validates what the wheelset models read
  AnalysisReport r;
  r.summary = {{"case", c.toJson()}, {"parameter_file", t.origin()}};
  r.summary["parameters"] = nlohmann::json::object();
  for (const auto& [k, e] : t.entries())
    // JSON has no infinity: a non-finite value (the conical tread's radius) is written as text.
    r.summary["parameters"][k] = {{"value", std::isfinite(e.value) ? nlohmann::json(e.value) : nlohmann::json(formatValue(e.value))},
                                  {"unit", e.unit},
                                  {"source", e.source},
                                  {"meaning", e.meaning}};
  return r;
}

}  // namespace wheelset::analyses
