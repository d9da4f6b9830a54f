#pragma once
// Harmonic receptances of a ContinuumChain: by modal superposition (for use) and exactly from
// the dynamic stiffness (all modes, for checking). Displacement per unit load: rad/(N m) in
// torsion, m/N in bending.

#include <string>
#include <vector>

#include "wheelset/wheelset/continuum_chain.hpp"
#include "wheelset/numerics/frequency_grid.hpp"

namespace wheelset {

/// A load of the excitation pattern: `amplitude` times the unit excitation at a node DOF.
struct PointLoad {
  double x_m;
  int dof;           // 0: rotation (torsion) / vertical displacement (bending); 1: slope
  double amplitude;  // dimensionless weight of the unit excitation
};

/// Where a response is read: any section x, state component `component` (0 = displacement).
struct Probe {
  std::string name;
  double x_m;
  int component = 0;
};

struct ReceptanceTable {
  std::string method;                       // how the columns were computed, with damping
  std::vector<double> frequency_hz;
  std::vector<std::string> names;           // one per probe
  std::vector<std::vector<Complex>> columns;  // columns[probe][frequency]
};

/// The beam and shaft models of the axle are meaningless far above a few kHz (no shear, no
/// cross-section modes); 20 kHz also keeps the segments' transfer matrices well conditioned.
inline constexpr double kMaxAxleFrequencyHz = 2e4;
/// Hysteretic loss factors above 2 describe no structural material.
inline constexpr double kMaxStructuralLossFactor = 2.0;
/// Throws ValidationError when the grid reaches above kMaxAxleFrequencyHz.
void requireAxleFrequencyRange(const FrequencyGrid& grid);

/// Modal superposition with the given modes (rigid ones undamped, elastic ones with viscous
/// modal damping ratio zeta): H = sum_n phi_n(out) phi_n(in) / (w_n^2 - w^2 + 2 i zeta w_n w).
template <class Field>
ReceptanceTable modalReceptance(const ContinuumChain<Field>& chain, const std::vector<ChainMode>& modes,
                                double damping_ratio, const FrequencyGrid& grid,
                                const std::vector<PointLoad>& loads, const std::vector<Probe>& probes);

/// Exact solution of the dynamic stiffness equations; hysteretic damping S(1 + i eta).
/// Loads must sit on nodes of the chain.
template <class Field>
ReceptanceTable exactReceptance(const ContinuumChain<Field>& chain, double loss_factor,
                                const FrequencyGrid& grid, const std::vector<PointLoad>& loads,
                                const std::vector<Probe>& probes);

}  // namespace wheelset
