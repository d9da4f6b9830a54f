#include "wheelset/wheelset/bending_model.hpp"

#include <cmath>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

constexpr double kSegmentsPerAxle = 8.0;  // max segment l/8: fixed-end segment modes > 5 kHz

ContinuumChain<BendingField> buildBendingChain(const WheelsetParameters& p, bool boxes) {
  p.validate();
  const BendingField::Section sec{p.material.youngs_modulus_pa * p.bendingMoment(), p.axleMassPerLength()};
  const double mw = p.wheelMass(), jw = p.wheelDiametralInertia();
  std::vector<ContinuumChain<BendingField>::Body> bodies = {
      {p.wheel1Position(), {mw, jw}},
      {p.wheel2Position(), {mw, jw}},
      {p.crown_position_m, {p.crown_mass_kg, p.crownDiametralInertia()}},
  };
  if (boxes) {
    const double mid = 0.5 * p.axle_length_m;
    bodies.push_back({mid - p.axle_box_half_spacing_m, {p.axle_box_mass_kg, 0.0}});
    bodies.push_back({mid + p.axle_box_half_spacing_m, {p.axle_box_mass_kg, 0.0}});
  }
  return ContinuumChain<BendingField>(p.axle_length_m, sec, bodies, p.axle_length_m / kSegmentsPerAxle);
}

}  // namespace

BendingModel::BendingModel(const WheelsetParameters& p, bool with_axle_boxes)
    : p_(p), chain_(buildBendingChain(p, with_axle_boxes)) {}

double BendingModel::symmetryIndex(const ChainMode& m) const {
  // Correlation of w(x) with its mirror image w(l - x), sampled along the axle.
  constexpr int kSamples = 201;
  double cross = 0.0, self = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = p_.axle_length_m * i / (kSamples - 1);
    const double w = chain_.modeState(m, x)[0];
    const double w_mirror = chain_.modeState(m, p_.axle_length_m - x)[0];
    cross += w * w_mirror;
    self += w * w;
  }
  return self > 0 ? cross / self : 0.0;
}

std::vector<PointLoad> BendingModel::symmetricLoad() const {
  return {{p_.wheel1Position(), 0, 1.0}, {p_.wheel2Position(), 0, 1.0}};
}
std::vector<PointLoad> BendingModel::antisymmetricLoad() const {
  return {{p_.wheel1Position(), 0, 1.0}, {p_.wheel2Position(), 0, -1.0}};
}
std::vector<Probe> BendingModel::wheelProbes() const {
  return {{"wheel1", p_.wheel1Position(), 0}, {"wheel2", p_.wheel2Position(), 0}};
}

ReceptanceTable BendingModel::modalReceptance(const FrequencyGrid& grid, int n_elastic,
                                              const std::vector<PointLoad>& loads,
                                              const std::vector<Probe>& probes) const {
  require(n_elastic >= 0, "modes", n_elastic, "modes >= 0");
  requireAxleFrequencyRange(grid);
  return wheelset::modalReceptance(chain_, chain_.modes(n_elastic), p_.modal_damping_ratio, grid, loads, probes);
}

ReceptanceTable BendingModel::exactReceptance(const FrequencyGrid& grid, double eta, const std::vector<PointLoad>& loads,
                                              const std::vector<Probe>& probes) const {
  requireInClosedRange("loss_factor", eta, 0.0, kMaxStructuralLossFactor);
  requireAxleFrequencyRange(grid);
  return wheelset::exactReceptance(chain_, eta, grid, loads, probes);
}

}  // namespace wheelset
