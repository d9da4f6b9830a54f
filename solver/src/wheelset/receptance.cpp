#include "wheelset/wheelset/receptance.hpp"

#include <numbers>
#include <stdexcept>

#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

#include "wheelset/wheelset/bending_field.hpp"
#include "wheelset/wheelset/torsion_field.hpp"

namespace wheelset {

void requireAxleFrequencyRange(const FrequencyGrid& grid) {
  require(grid[grid.size() - 1] <= kMaxAxleFrequencyHz, "frequency_grid.max", grid[grid.size() - 1],
          "frequency_grid.max <= 20000 Hz (range of the axle models)");
}

template <class Field>
ReceptanceTable modalReceptance(const ContinuumChain<Field>& chain, const std::vector<ChainMode>& modes,
                                double zeta, const FrequencyGrid& grid, const std::vector<PointLoad>& loads,
                                const std::vector<Probe>& probes) {
  ReceptanceTable t;
  t.method = "modal: " + std::to_string(modes.size()) + " modes (rigid undamped), zeta = " + std::to_string(zeta);
  t.frequency_hz = grid.hz();
  // Modal participation of the load pattern and modal amplitudes at the probes.
  std::vector<double> participation(modes.size(), 0.0);
  for (std::size_t n = 0; n < modes.size(); ++n)
    for (const PointLoad& l : loads) participation[n] += l.amplitude * chain.modeState(modes[n], l.x_m)[l.dof];
  for (const Probe& p : probes) {
    t.names.push_back(p.name);
    std::vector<double> at(modes.size());
    for (std::size_t n = 0; n < modes.size(); ++n) at[n] = chain.modeState(modes[n], p.x_m)[p.component];
    std::vector<Complex> col(grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const double w = 2.0 * std::numbers::pi * grid[i];
      Complex h = 0.0;
      for (std::size_t n = 0; n < modes.size(); ++n) {
        const double wn = modes[n].omega_rad_s;
        const double z = modes[n].rigid ? 0.0 : zeta;
        h += at[n] * participation[n] / Complex(wn * wn - w * w, 2.0 * z * wn * w);
      }
      col[i] = h;
    }
    t.columns.push_back(std::move(col));
  }
  return t;
}

template <class Field>
ReceptanceTable exactReceptance(const ContinuumChain<Field>& chain, double eta, const FrequencyGrid& grid,
                                const std::vector<PointLoad>& loads, const std::vector<Probe>& probes) {
  ReceptanceTable t;
  t.method = "exact dynamic stiffness, hysteretic loss factor eta = " + std::to_string(eta);
  t.frequency_hz = grid.hz();
  Eigen::VectorXcd f = Eigen::VectorXcd::Zero(chain.dofCount());
  for (const PointLoad& l : loads) {
    const int node = chain.nodeAt(l.x_m);
    if (node < 0) throw std::logic_error("exactReceptance: load not on a node of the chain");
    f[node * ContinuumChain<Field>::kDof + l.dof] += l.amplitude;
  }
  t.names.reserve(probes.size());
  for (const Probe& p : probes) t.names.push_back(p.name);
  t.columns.assign(probes.size(), std::vector<Complex>(grid.size()));
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double w = 2.0 * std::numbers::pi * grid[i];
    const Eigen::VectorXcd u = chain.solve(w, eta, f);
    for (std::size_t p = 0; p < probes.size(); ++p) {
      const Complex h = chain.template state<Complex>(u, w, Complex(1.0, eta), probes[p].x_m)[probes[p].component];
      requireFiniteResult("receptance " + probes[p].name, std::abs(h), "at " + formatValue(grid[i]) + " Hz");
      t.columns[p][i] = h;
    }
  }
  return t;
}

template ReceptanceTable modalReceptance<TorsionField>(const ContinuumChain<TorsionField>&, const std::vector<ChainMode>&,
                                                       double, const FrequencyGrid&, const std::vector<PointLoad>&,
                                                       const std::vector<Probe>&);
template ReceptanceTable modalReceptance<BendingField>(const ContinuumChain<BendingField>&, const std::vector<ChainMode>&,
                                                       double, const FrequencyGrid&, const std::vector<PointLoad>&,
                                                       const std::vector<Probe>&);
template ReceptanceTable exactReceptance<TorsionField>(const ContinuumChain<TorsionField>&, double, const FrequencyGrid&,
                                                       const std::vector<PointLoad>&, const std::vector<Probe>&);
template ReceptanceTable exactReceptance<BendingField>(const ContinuumChain<BendingField>&, double, const FrequencyGrid&,
                                                       const std::vector<PointLoad>&, const std::vector<Probe>&);

}  // namespace wheelset
