#include "design_grid.hpp"

#include "design_model.hpp"

namespace wheelset::optimiser::detail {

BestOnGrid bestOnGrid(const DesignProblem& p, int levels, int threads) {
  DesignModel m(p, threads);
  const std::size_t n = p.variables.size();
  std::vector<std::vector<double>> points;
  std::size_t count = 1;
  for (std::size_t j = 0; j < n; ++j) count *= static_cast<std::size_t>(levels);
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<double> x(n);
    std::size_t rest = k;
    for (std::size_t j = 0; j < n; ++j) {
      const auto level = static_cast<double>(rest % static_cast<std::size_t>(levels));
      rest /= static_cast<std::size_t>(levels);
      x[j] = p.variables[j].lower + (p.variables[j].upper - p.variables[j].lower) * level / (levels - 1);
    }
    points.push_back(x);
  }
  const std::vector<PointValues> v = m.evaluate(points);
  BestOnGrid best;
  best.evaluations = m.caseEvaluations();
  const std::size_t nc = m.constraints().size();
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!v[k].ok) continue;
    const std::vector<double> c = m.unscaled(v[k].constraints);
    bool feasible = true;
    for (std::size_t i = 0; i + 1 < nc; ++i) {
      const OutputBound& b = p.constraints[m.constraints()[i].bound];
      feasible = feasible && c[i] >= b.lower && c[i] <= b.upper;
    }
    if (!feasible || (best.found && c[nc - 1] >= best.versus)) continue;
    best.found = true;
    best.versus = c[nc - 1];
    for (std::size_t j = 0; j < n; ++j) best.variables[p.variables[j].name] = points[k][j];
  }
  return best;
}

}  // namespace wheelset::optimiser::detail
