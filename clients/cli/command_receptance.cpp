#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "common.hpp"
#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/wheelset/torsion_model.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

int runReceptance(const std::vector<std::string>& argv) {
  const Args a(argv, {"params", "wear", "crown-position", "model", "method", "modes", "fmin", "fmax", "points",
                      "loss-factor", "out"},
               {"json", "axle-boxes"});
  const ParameterTable t = loadTable(a);
  const WheelsetParameters p = loadWheelset(a, t);
  const std::string model = a.text("model", "torsion");
  const std::string method = a.text("method", "modal");
  if (model != "torsion" && model != "bending")
    throw ValidationError("--model", "'" + model + "'", "--model is torsion or bending");
  if (method != "modal" && method != "exact")
    throw ValidationError("--method", "'" + method + "'", "--method is modal or exact");
  if (method == "exact" && a.has("modes"))
    throw ValidationError("--modes", a.text("modes", ""), "applies to --method modal (exact uses all modes)");
  if (method == "modal" && a.has("loss-factor"))
    throw ValidationError("--loss-factor", a.text("loss-factor", ""), "applies to --method exact (modal uses zeta_t)");
  const int n = a.integer("modes", 2);
  require(n >= 0 && n <= 50, "--modes", n, "0 <= --modes <= 50");
  const int points = a.integer("points", 2000);
  require(points >= 2 && points <= 1000000, "--points", points, "2 <= --points <= 1000000");
  const FrequencyGrid grid = FrequencyGrid::linear(a.number("fmin", 1.0), a.number("fmax", 1000.0), points);
  // Hysteretic loss factor equal to the viscous modal damping at resonance: eta = 2 zeta.
  const double eta = a.number("loss-factor", 2.0 * p.modal_damping_ratio);
  const std::string out = a.text("out", "receptance_" + model + ".csv");

  ReceptanceTable table;
  std::string unit;
  if (model == "torsion") {
    const TorsionModel m(p);
    unit = "rad_per_Nm";
    table = method == "modal" ? m.modalReceptance(grid, n, m.standardProbes())
                              : m.exactReceptance(grid, eta, m.standardProbes());
  } else {
    const BendingModel m(p, a.flag("axle-boxes"));
    unit = "m_per_N";
    const auto run = [&](const std::vector<PointLoad>& loads) {
      return method == "modal" ? m.modalReceptance(grid, n, loads, m.wheelProbes())
                               : m.exactReceptance(grid, eta, loads, m.wheelProbes());
    };
    const ReceptanceTable sym = run(m.symmetricLoad()), anti = run(m.antisymmetricLoad());
    table = sym;
    table.method = sym.method + "; columns sym_*: Q1 = Q2 = 1 N, anti_*: Q1 = -Q2 = 1 N";
    table.names.clear();
    table.columns.clear();
    for (std::size_t c = 0; c < sym.names.size(); ++c) {
      table.names.push_back("sym_" + sym.names[c]);
      table.columns.push_back(sym.columns[c]);
    }
    for (std::size_t c = 0; c < anti.names.size(); ++c) {
      table.names.push_back("anti_" + anti.names[c]);
      table.columns.push_back(anti.columns[c]);
    }
  }
  writeReceptanceCsv(out, table, unit);
  if (a.flag("json")) {
    nlohmann::json j = {{"wheelset", describeWheelset(p, t)}, {"model", model}, {"csv", out}};
    j["receptance"] = receptanceJson(table, unit);
    std::cout << j.dump() << '\n';
    return 0;
  }
  std::printf("%s receptance (%s), %zu points %.1f-%.1f Hz -> %s\n", model.c_str(), table.method.c_str(), grid.size(),
              grid[0], grid[grid.size() - 1], out.c_str());
  return 0;
}

}  // namespace wheelset::cli
