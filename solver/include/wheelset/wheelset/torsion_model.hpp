#pragma once
// Torsion of the driving wheelset (MODEL.md §1): a free circular shaft (G Ip, rho Ip) with the
// two wheels (J_xr, from the wheel geometry and wear state) at x = a and l - a and the gear
// crown (J_xc) at x = b; the torque C acts at the crown. Exact modes and receptances through
// ContinuumChain<TorsionField>.

#include <vector>

#include "wheelset/wheelset/continuum_chain.hpp"
#include "wheelset/wheelset/receptance.hpp"
#include "wheelset/wheelset/torsion_field.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset {

class TorsionModel {
 public:
  /// Validates p. `extra_crown_inertia_kgm2` (>= 0) is added at the crown: the drive model puts
  /// the pinion's i^2 J_p there so that its modal basis includes it.
  explicit TorsionModel(const WheelsetParameters& p, double extra_crown_inertia_kgm2 = 0.0);

  const WheelsetParameters& parameters() const { return p_; }
  const ContinuumChain<TorsionField>& chain() const { return chain_; }
  /// Sum of all axial inertias (shaft, wheels, crown), kg m^2: 1 / phi_0^2 of the rigid mode.
  double totalInertia() const;

  /// The rigid mode followed by the first n_elastic elastic modes (mass-normalised).
  std::vector<ChainMode> modes(int n_elastic = 2) const { return chain_.modes(n_elastic); }

  /// Unit torque at the crown.
  std::vector<PointLoad> crownTorque() const { return {{p_.crown_position_m, 0, 1.0}}; }
  /// Rotation at wheel 1, wheel 2 and the crown.
  std::vector<Probe> standardProbes() const;

  /// theta(x)/C by rigid + n_elastic modes with the wheelset's modal damping ratio.
  ReceptanceTable modalReceptance(const FrequencyGrid& grid, int n_elastic, const std::vector<Probe>& probes) const;
  /// theta(x)/C exactly (all modes), hysteretic loss factor eta on G.
  ReceptanceTable exactReceptance(const FrequencyGrid& grid, double loss_factor, const std::vector<Probe>& probes) const;

 private:
  WheelsetParameters p_;
  double extra_crown_inertia_;
  ContinuumChain<TorsionField> chain_;
};

}  // namespace wheelset
