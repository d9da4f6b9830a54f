#include "wheelset/wheelset/torsion_model.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

constexpr double kSegmentsPerAxle = 8.0;  // max segment l/8: fixed-end segment modes > 4 kHz

ContinuumChain<TorsionField> buildTorsionChain(const WheelsetParameters& p, double extra) {
  p.validate();
  requireNonNegative("extra_crown_inertia", extra);
  const TorsionField::Section sec{p.material.shear_modulus_pa * p.polarMoment(),
                                  p.material.density_kg_m3 * p.polarMoment()};
  const double jw = p.wheelAxialInertia();
  std::vector<ContinuumChain<TorsionField>::Body> bodies = {
      {p.wheel1Position(), {jw}},
      {p.wheel2Position(), {jw}},
      {p.crown_position_m, {p.crown_axial_inertia_kgm2 + extra}},
  };
  return ContinuumChain<TorsionField>(p.axle_length_m, sec, bodies, p.axle_length_m / kSegmentsPerAxle);
}

}  // namespace

TorsionModel::TorsionModel(const WheelsetParameters& p, double extra)
    : p_(p), extra_crown_inertia_(extra), chain_(buildTorsionChain(p, extra)) {}

double TorsionModel::totalInertia() const {
  return chain_.section().inertia_per_length * p_.axle_length_m + 2.0 * p_.wheelAxialInertia() +
         p_.crown_axial_inertia_kgm2 + extra_crown_inertia_;
}

std::vector<Probe> TorsionModel::standardProbes() const {
  return {{"wheel1", p_.wheel1Position(), 0}, {"wheel2", p_.wheel2Position(), 0}, {"crown", p_.crown_position_m, 0}};
}

ReceptanceTable TorsionModel::modalReceptance(const FrequencyGrid& grid, int n_elastic,
                                              const std::vector<Probe>& probes) const {
  require(n_elastic >= 0, "modes", n_elastic, "modes >= 0");
  requireAxleFrequencyRange(grid);
  return wheelset::modalReceptance(chain_, chain_.modes(n_elastic), p_.modal_damping_ratio, grid, crownTorque(), probes);
}

ReceptanceTable TorsionModel::exactReceptance(const FrequencyGrid& grid, double eta,
                                              const std::vector<Probe>& probes) const {
  requireInClosedRange("loss_factor", eta, 0.0, kMaxStructuralLossFactor);
  requireAxleFrequencyRange(grid);
  return wheelset::exactReceptance(chain_, eta, grid, crownTorque(), probes);
}

}  // namespace wheelset
