#pragma once
// Exact frequency-domain model of a free–free one-dimensional continuum (a shaft in torsion or
// a beam in bending, chosen by Field) of uniform section, with rigid bodies lumped at nodes.
//
// Method: each segment between nodes is represented by its exact dynamic stiffness matrix,
// built from the segment's transfer matrix (no discretisation error). Natural frequencies are
// isolated by the Wittrick–Williams count J(omega) = sum_e J0_e(omega) + s{K(omega)} (the number
// of natural frequencies strictly below omega), so bisection on J cannot miss a root, even
// close or repeated ones. Mode shapes are null vectors of K(omega_n), continued exactly into
// the segments, and normalised to unit modal inertia.
//
// Segments are subdivided to at most `max_segment_m`: this keeps the segments' own
// fixed-end frequencies far above the modes of interest, so a mode shape never vanishes at
// every node (the case in which a null vector cannot represent it). The model stays exact.

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/Eigenvalues>
#include <array>
#include <complex>
#include <vector>

#include "wheelset/numerics/complex.hpp"

namespace wheelset {

/// One natural mode of a chain: frequency and nodal displacements (DOF-major per node),
/// normalised to unit modal inertia.
struct ChainMode {
  double omega_rad_s = 0.0;
  bool rigid = false;
  Eigen::VectorXd nodal;
  double frequencyHz() const;
};

template <class Field>
class ContinuumChain {
 public:
  static constexpr int kDof = Field::kDofPerNode;
  static constexpr int kState = 2 * kDof;
  using Section = typename Field::Section;
  template <class S> using State = Eigen::Matrix<S, kState, 1>;

  /// A rigid body at x: inertia per nodal DOF (torsion: J; bending: mass M, rotary inertia J).
  struct Body {
    double x_m;
    std::array<double, kDof> inertia;
  };

  /// Builds the chain on [0, length]; bodies closer than 1e-9 m share a node.
  /// Preconditions (checked by the callers' parameter validation): length > 0, bodies inside.
  ContinuumChain(double length_m, Section section, const std::vector<Body>& bodies,
                 double max_segment_m);

  double length() const { return length_; }
  const Section& section() const { return section_; }
  const std::vector<double>& nodes() const { return nodes_; }
  int dofCount() const { return static_cast<int>(nodes_.size()) * kDof; }
  /// Index of the node at x (within 1e-9 m); -1 if x is not a node.
  int nodeAt(double x_m) const;

  /// Assembled dynamic stiffness K(omega) - omega^2 M_lumped; stiffness_factor = 1 + i eta.
  template <class S>
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> dynamicStiffness(double omega, S stiffness_factor) const;

  /// Wittrick–Williams: number of natural frequencies (rigid modes included) below omega > 0.
  int modesBelow(double omega_rad_s) const;

  /// Inertia and determinant of the real K(omega) by block LDL^T along the chain (the matrix is
  /// block tridiagonal): O(nodes) instead of an O(n^3) eigen-decomposition.
  struct StiffnessInertia {
    int negative = 0;          // negative eigenvalues of K(omega)
    int clamped = 0;           // J0: fixed-end segment frequencies below omega
    double log_abs_det = 0.0;  // log |det K(omega)|
    int det_sign = 1;
  };
  StiffnessInertia inertia(double omega_rad_s) const;

  /// The rigid modes followed by the first n_elastic elastic modes, mass-normalised and
  /// mutually orthogonal.
  std::vector<ChainMode> modes(int n_elastic) const;

  /// Exact state y(x) (see Field) for nodal displacements u at frequency omega.
  template <class S>
  State<S> state(const Eigen::Matrix<S, Eigen::Dynamic, 1>& u, double omega, S stiffness_factor,
                 double x_m) const;
  /// State of a mode at x.
  State<double> modeState(const ChainMode& m, double x_m) const;

  /// Mass inner product of two modes: integral mu w_a w_b dx + sum of lumped inertia terms.
  double massProduct(const ChainMode& a, const ChainMode& b) const;

  /// Exact harmonic response: nodal displacements for nodal loads f at omega, with hysteretic
  /// loss factor eta on the section stiffness (eta = 0: undamped).
  Eigen::VectorXcd solve(double omega, double loss_factor, const Eigen::VectorXcd& f) const;

 private:
  /// Exact dynamic stiffness of one segment of length len (end DOFs [left; right]).
  template <class S>
  Eigen::Matrix<S, kState, kState> segmentStiffness(double omega, S stiffness_factor, double len) const {
    const auto t = Field::transfer(section_, stiffness_factor, omega, len);
    Eigen::Matrix<S, kState, kState> f;
    f.template topRows<kDof>() = Field::forceLeft(section_, stiffness_factor);
    f.template bottomRows<kDof>() = Field::forceRight(section_, stiffness_factor) * t;
    const Eigen::Matrix<S, kState, kState> ke = f * segmentLeftStateMap(omega, stiffness_factor, len);
    return S(0.5) * (ke + ke.transpose());  // exact K_e is symmetric; remove round-off asymmetry
  }

  /// Inverse of D, the map from a segment's left state y(0) to its end displacements
  /// [u(0); u(L)]: gives the state inside a segment from its nodal displacements.
  template <class S>
  Eigen::Matrix<S, kState, kState> segmentLeftStateMap(double omega, S stiffness_factor, double len) const {
    const auto t = Field::transfer(section_, stiffness_factor, omega, len);
    Eigen::Matrix<S, kState, kState> d = Eigen::Matrix<S, kState, kState>::Zero();
    d.template topLeftCorner<kDof, kDof>().setIdentity();
    d.template bottomRows<kDof>() = t.template topRows<kDof>();
    return d.inverse();
  }

  double length_;
  Section section_;
  std::vector<double> nodes_;
  std::vector<std::array<double, kDof>> lumped_;  // per node
};

}  // namespace wheelset

#include "wheelset/wheelset/bending_field.hpp"
#include "wheelset/wheelset/torsion_field.hpp"

namespace wheelset {
extern template class ContinuumChain<TorsionField>;
extern template class ContinuumChain<BendingField>;

}  // namespace wheelset
