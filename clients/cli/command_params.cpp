#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"

#include <nlohmann/json.hpp>

#include "wheelset/parameters/wheelset_parameters.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

int runParams(const std::vector<std::string>& argv) {
  const Args a(argv, {"params"}, {"json"});
  const ParameterTable t = loadTable(a);
  WheelsetParameters::fromTable(t);  // validates what the wheelset models read
  if (a.flag("json")) {
    nlohmann::json j = {{"parameter_file", t.origin()}};
    for (const auto& [k, e] : t.entries())
      // JSON has no infinity: a non-finite value (the conical tread's radius) is written as text.
      j["parameters"][k] = {{"value", std::isfinite(e.value) ? nlohmann::json(e.value) : nlohmann::json(formatValue(e.value))},
                            {"unit", e.unit},
                            {"source", e.source},
                            {"meaning", e.meaning}};
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << "Parameter set: " << t.origin() << "\n";
  for (const auto& [k, e] : t.entries())
    std::cout << "  " << k << " = " << e.value << ' ' << e.unit << "  [" << e.source << "] " << e.meaning << '\n';
  return 0;
}

}  // namespace wheelset::cli
