// wheelset outputs: every named output (--outputs, --objective, --constraint) with its unit, its
// meaning and what it costs to compute, from the library's table (case_evaluation.hpp).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "args.hpp"

#include "commands.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/case/version.hpp"

namespace wheelset::cli {

std::string outputsUsage() {
  return "wheelset outputs [--json]\n"
         "Lists every named output that study --outputs, optimise --objective / --constraint and identify's\n"
         "outputs measurements accept: its name (with its unit), its unit, its meaning, and what a case\n"
         "evaluates to compute it (its cost, cheapest first: stationary regime, linear eigenvalues,\n"
         "vertical loads, linearised forced response, Campbell diagram, time-domain integration,\n"
         "bifurcation (continuation)), then each cost's typical time for one case (one thread, the\n"
         "adhesion-limit reference case, measured on 2 cores; the bifurcation's with a subcritical Hopf\n"
         "point, whose cycles are continued: without one it takes about 0.005 s). Outputs of one case\n"
         "share the work: asking for several of one cost costs about as much as one. Writes no file.\n"
         "options:\n"
         "  --json                 print {model_version, outputs: [{name, unit, meaning, cost}],\n"
         "                         costs: [{cost, work, typical_seconds}]} on stdout\n"
         "exit codes:\n"
         "  0  success\n"
         "  2  invalid input: an unknown option (the message names it)\n"
         "example:\n"
         "  wheelset outputs --json\n";
}

int runOutputs(const std::vector<std::string>& argv) {
  const Args a(argv, {}, {"json"});
  if (a.flag("json")) {
    nlohmann::json outputs = nlohmann::json::array(), costs = nlohmann::json::array();
    for (const CaseOutputInfo& o : caseOutputs())
      outputs.push_back({{"name", o.name}, {"unit", o.unit}, {"meaning", o.meaning}, {"cost", info(o.cost).name}});
    for (const OutputCostInfo& c : outputCosts())
      costs.push_back({{"cost", c.name}, {"work", c.work}, {"typical_seconds", c.typical_seconds}});
    std::cout << nlohmann::json{{"model_version", modelVersion()}, {"outputs", outputs}, {"costs", costs}}.dump(2) << '\n';
    return 0;
  }
  std::printf("%zu named outputs (%s), for --outputs, --objective and --constraint:\n", caseOutputs().size(),
              modelVersion().c_str());
  std::printf("  %-38s %-6s %-27s %s\n", "name", "unit", "cost", "meaning");
  for (const CaseOutputInfo& o : caseOutputs())
    std::printf("  %-38s %-6s %-27s %s\n", o.name, o.unit, info(o.cost).name, o.meaning);
  std::printf("what a case evaluates for each cost (outputs of one case share the work), and its typical time\n"
              "(one case, one thread, the adhesion-limit reference case, measured on 2 cores; the bifurcation's\n"
              "with a subcritical Hopf point):\n");
  for (const OutputCostInfo& c : outputCosts())
    std::printf("  %-27s ~%5.2f s  %s\n", c.name, c.typical_seconds, c.work);
  return 0;
}

}  // namespace wheelset::cli
