#pragma once
// JSON forms of results that several analyses and front-ends report.

#include <nlohmann/json.hpp>

#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/drive/drive_linear.hpp"
#include "wheelset/drive/stationary_regime.hpp"
#include "wheelset/parameters/parameter_table.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset {

nlohmann::json wheelsetJson(const WheelsetParameters& p, const ParameterTable& t);
nlohmann::json regimeJson(const StationaryRegime& r);
nlohmann::json stabilityJson(const StabilityResult& s);
nlohmann::json limitCycleJson(const LimitCycle& c);

}  // namespace wheelset
