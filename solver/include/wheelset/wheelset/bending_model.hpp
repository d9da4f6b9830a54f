#pragma once
// Vertical bending of the driving wheelset (MODEL.md §2): a free Euler–Bernoulli beam (EI_y
// from the effective bending diameter, rho A from the mean diameter) carrying rigid bodies
// (mass and rotary inertia about a diameter): the wheels at a and l - a, the crown at b, and,
// for the vertical track model, the two axle boxes at l/2 -+ half spacing (mass only).
// Vertical forces Q1, Q2 act at the wheels. Exact modes and receptances through
// ContinuumChain<BendingField>.

#include <vector>

#include "wheelset/wheelset/bending_field.hpp"
#include "wheelset/wheelset/continuum_chain.hpp"
#include "wheelset/wheelset/receptance.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace wheelset {

class BendingModel {
 public:
  explicit BendingModel(const WheelsetParameters& p, bool with_axle_boxes = false);

  const WheelsetParameters& parameters() const { return p_; }
  const ContinuumChain<BendingField>& chain() const { return chain_; }

  /// Bounce and roll (rigid) followed by the first n_elastic elastic modes.
  std::vector<ChainMode> modes(int n_elastic = 2) const { return chain_.modes(n_elastic); }
  /// Symmetry index of a mode: correlation of w(x) with w(l - x) along the axle, +1 symmetric,
  /// -1 antisymmetric (exactly +-1 only with the crown in the middle). The wheels sit near the
  /// nodes of the first bending mode, so their displacements alone cannot classify it.
  double symmetryIndex(const ChainMode& m) const;

  /// Unit forces Q1 = Q2 = 1 (symmetric) or Q1 = 1, Q2 = -1 (antisymmetric).
  std::vector<PointLoad> symmetricLoad() const;
  std::vector<PointLoad> antisymmetricLoad() const;
  /// Vertical displacement at wheel 1 and wheel 2.
  std::vector<Probe> wheelProbes() const;

  ReceptanceTable modalReceptance(const FrequencyGrid& grid, int n_elastic, const std::vector<PointLoad>& loads,
                                  const std::vector<Probe>& probes) const;
  ReceptanceTable exactReceptance(const FrequencyGrid& grid, double loss_factor, const std::vector<PointLoad>& loads,
                                  const std::vector<Probe>& probes) const;

 private:
  WheelsetParameters p_;
  ContinuumChain<BendingField> chain_;
};

}  // namespace wheelset
