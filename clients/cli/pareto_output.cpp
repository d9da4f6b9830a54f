// What `wheelset pareto` prints and writes, apart from the command (which runs Ipopt, in
// wheelset-optimise) so that `wheelset job get|watch` of a Pareto job prints it without Ipopt.
#include "pareto_output.hpp"

#include <fstream>
#include <iostream>

#include "common.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/optimiser/pareto_report.hpp"

namespace wheelset::cli {

void printPareto(const Args& a, const optimiser::ParetoSpec& spec, const optimiser::ParetoResult& r, double wall_time_s) {
  const std::string path = outputFile(a, "pareto.csv");
  {
    std::ofstream f(path);
    if (!f) throw ValidationError("--out-dir", "'" + a.text("out-dir", ".") + "'", "--out-dir is a writable directory");
    writeCsv(f, optimiser::paretoTable(spec, r));
  }
  nlohmann::json j = optimiser::paretoJson(spec, r);
  j["csv"] = path;
  j["wall_time_s"] = wall_time_s;
  const std::string json_path = outputFile(a, "pareto.json");
  std::ofstream(json_path) << j.dump(2) << '\n';
  if (a.flag("json")) std::cout << j.dump(2) << '\n';
  else std::cout << optimiser::paretoText(spec, r) << "-> " << path << ", " << json_path << " (" << wall_time_s << " s)\n";
}

}  // namespace wheelset::cli
