#include "wheelset/wheelset/continuum_chain.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "wheelset/wheelset/bending_field.hpp"
#include "wheelset/numerics/gauss_legendre.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/wheelset/torsion_field.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {
constexpr double kNodeMergeTolerance_m = 1e-9;   // bodies this close share a node
constexpr double kRootRelativeTolerance = 1e-13; // bisection stops at this relative width
constexpr int kMaxRefinementIterations = 200;     // Illinois converges in ~10 steps; a cap, then an error
constexpr int kQuadraturePoints = 12;            // per segment; segments are << a wavelength
}  // namespace

double ChainMode::frequencyHz() const { return omega_rad_s / (2.0 * std::numbers::pi); }

template <class Field>
ContinuumChain<Field>::ContinuumChain(double length_m, Section section, const std::vector<Body>& bodies,
                                      double max_segment_m)
    : length_(length_m), section_(section) {
  assert(length_m > 0 && max_segment_m > 0);
  std::vector<std::pair<double, std::array<double, kDof>>> pts;
  std::array<double, kDof> zero{};
  pts.push_back({0.0, zero});
  pts.push_back({length_m, zero});
  for (const Body& b : bodies) pts.push_back({b.x_m, b.inertia});
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Merge coincident points, summing inertias.
  std::vector<std::pair<double, std::array<double, kDof>>> merged;
  for (const auto& p : pts) {
    if (!merged.empty() && std::abs(p.first - merged.back().first) < kNodeMergeTolerance_m) {
      for (int d = 0; d < kDof; ++d) merged.back().second[d] += p.second[d];
    } else {
      merged.push_back(p);
    }
  }
  // Subdivide long segments (nodes without inertia).
  for (std::size_t i = 0; i < merged.size(); ++i) {
    if (i > 0) {
      const double x0 = merged[i - 1].first, x1 = merged[i].first;
      const int pieces = static_cast<int>(std::ceil((x1 - x0) / max_segment_m));
      for (int k = 1; k < pieces; ++k) {
        nodes_.push_back(x0 + (x1 - x0) * k / pieces);
        lumped_.push_back(zero);
      }
    }
    nodes_.push_back(merged[i].first);
    lumped_.push_back(merged[i].second);
  }
}

template <class Field>
int ContinuumChain<Field>::nodeAt(double x_m) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (std::abs(nodes_[i] - x_m) < kNodeMergeTolerance_m) return static_cast<int>(i);
  return -1;
}

template <class Field>
template <class S>
Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> ContinuumChain<Field>::dynamicStiffness(double omega,
                                                                                         S factor) const {
  const int n = dofCount();
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> k = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>::Zero(n, n);
  for (std::size_t e = 0; e + 1 < nodes_.size(); ++e)
    k.template block<kState, kState>(static_cast<int>(e) * kDof, static_cast<int>(e) * kDof) +=
        segmentStiffness(omega, factor, nodes_[e + 1] - nodes_[e]);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    for (int d = 0; d < kDof; ++d)
      k(static_cast<int>(i) * kDof + d, static_cast<int>(i) * kDof + d) -= omega * omega * lumped_[i][d];
  return k;
}

template <class Field>
typename ContinuumChain<Field>::StiffnessInertia ContinuumChain<Field>::inertia(double omega) const {
  using Block = Eigen::Matrix<double, kDof, kDof>;
  StiffnessInertia out;
  const std::size_t n = nodes_.size();
  Block pivot = Block::Zero();   // D_i of the block LDL^T, accumulated node by node
  Block coupling = Block::Zero();  // K(i-1, i)
  Eigen::Matrix<double, kState, kState> segment = Eigen::Matrix<double, kState, kState>::Zero(), next = segment;
  for (std::size_t i = 0; i < n; ++i) {
    Block diag = Block::Zero();
    for (int d = 0; d < kDof; ++d) diag(d, d) = -omega * omega * lumped_[i][d];
    if (i > 0) diag += segment.template bottomRightCorner<kDof, kDof>();  // segment (i-1, i)
    if (i + 1 < n) {
      next = segmentStiffness(omega, 1.0, nodes_[i + 1] - nodes_[i]);
      diag += next.template topLeftCorner<kDof, kDof>();
      out.clamped += Field::clampedModesBelow(section_, omega, nodes_[i + 1] - nodes_[i]);
    }
    if (i > 0) diag -= coupling.transpose() * pivot.inverse() * coupling;
    pivot = diag;
    const Eigen::SelfAdjointEigenSolver<Block> es(pivot, Eigen::EigenvaluesOnly);
    for (int d = 0; d < kDof; ++d) {
      const double ev = es.eigenvalues()[d];
      if (ev == 0.0 || !std::isfinite(ev)) {
        // Singular pivot (measure zero): fall back to the full eigen-decomposition.
        const Eigen::MatrixXd k = dynamicStiffness<double>(omega, 1.0);
        const Eigen::VectorXd all = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k, Eigen::EigenvaluesOnly).eigenvalues();
        out.negative = 0;
        out.log_abs_det = 0.0;
        out.det_sign = 1;
        for (int q = 0; q < all.size(); ++q) {
          out.negative += all[q] < 0.0;
          out.log_abs_det += std::log(std::abs(all[q]));
          if (all[q] < 0.0) out.det_sign = -out.det_sign;
        }
        if (i + 1 < n)
          for (std::size_t e = i + 1; e + 1 < n; ++e)
            out.clamped += Field::clampedModesBelow(section_, omega, nodes_[e + 1] - nodes_[e]);
        return out;
      }
      out.negative += ev < 0.0;
      if (ev < 0.0) out.det_sign = -out.det_sign;
      out.log_abs_det += std::log(std::abs(ev));
    }
    if (i + 1 < n) {
      coupling = next.template topRightCorner<kDof, kDof>();
      segment = next;
    }
  }
  return out;
}

template <class Field>
int ContinuumChain<Field>::modesBelow(double omega) const {
  const StiffnessInertia in = inertia(omega);
  return in.clamped + in.negative;
}

template <class Field>
template <class S>
typename ContinuumChain<Field>::template State<S> ContinuumChain<Field>::state(
    const Eigen::Matrix<S, Eigen::Dynamic, 1>& u, double omega, S factor, double x) const {
  assert(x >= -kNodeMergeTolerance_m && x <= length_ + kNodeMergeTolerance_m);
  auto it = std::upper_bound(nodes_.begin(), nodes_.end(), x);
  std::size_t e = (it == nodes_.begin()) ? 0 : static_cast<std::size_t>(it - nodes_.begin()) - 1;
  if (e + 1 >= nodes_.size()) e = nodes_.size() - 2;
  const double len = nodes_[e + 1] - nodes_[e];
  Eigen::Matrix<S, kState, 1> ends;
  ends.template head<kDof>() = u.template segment<kDof>(static_cast<int>(e) * kDof);
  ends.template tail<kDof>() = u.template segment<kDof>(static_cast<int>(e + 1) * kDof);
  const State<S> y0 = segmentLeftStateMap(omega, factor, len) * ends;
  return Field::transfer(section_, factor, omega, x - nodes_[e]) * y0;
}

template <class Field>
typename ContinuumChain<Field>::template State<double> ContinuumChain<Field>::modeState(const ChainMode& m,
                                                                                        double x) const {
  return state<double>(m.nodal, m.omega_rad_s, 1.0, x);
}

template <class Field>
double ContinuumChain<Field>::massProduct(const ChainMode& a, const ChainMode& b) const {
  static const QuadratureRule rule = gaussLegendre(kQuadraturePoints);
  double sum = 0.0;
  for (std::size_t e = 0; e + 1 < nodes_.size(); ++e) {
    const double x0 = nodes_[e], len = nodes_[e + 1] - nodes_[e];
    for (std::size_t q = 0; q < rule.points.size(); ++q) {
      const double x = x0 + rule.points[q] * len;
      sum += rule.weights[q] * len * section_.inertia_per_length * modeState(a, x)[0] * modeState(b, x)[0];
    }
  }
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    for (int d = 0; d < kDof; ++d) {
      const int idx = static_cast<int>(i) * kDof + d;
      sum += lumped_[i][d] * a.nodal[idx] * b.nodal[idx];
    }
  return sum;
}

template <class Field>
std::vector<ChainMode> ContinuumChain<Field>::modes(int n_elastic) const {
  assert(n_elastic >= 0);
  std::vector<ChainMode> out;
  const int n = dofCount();
  // Rigid modes: Gram–Schmidt in the mass inner product.
  for (int r = 0; r < Field::kRigidModes; ++r) {
    ChainMode m;
    m.rigid = true;
    m.nodal.resize(n);
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      m.nodal.template segment<kDof>(static_cast<int>(i) * kDof) = Field::rigidState(r, nodes_[i]).template head<kDof>();
    for (const ChainMode& prev : out) m.nodal -= massProduct(m, prev) * prev.nodal;
    m.nodal /= std::sqrt(massProduct(m, m));
    out.push_back(std::move(m));
  }
  if (n_elastic == 0) return out;

  // Bracket: grow the upper bound until it lies above the last wanted mode.
  const int wanted = Field::kRigidModes + n_elastic;
  std::vector<std::pair<double, int>> evaluated;  // (omega, count), for tighter brackets
  auto count = [&](double w) {
    const int c = modesBelow(w);
    evaluated.push_back({w, c});
    return c;
  };
  double hi = 2.0 * std::numbers::pi * 10.0;
  for (int it = 0; count(hi) < wanted; ++it) {
    if (it > 60)
      throw ValidationError("modes", std::to_string(wanted),
                            "the first modes lie below 6e19 rad/s (section and inertias within range)");
    hi *= 2.0;
  }
  std::vector<double> omegas;
  for (int m = Field::kRigidModes; m < wanted; ++m) {
    double lo = 0.0, up = hi;
    for (const auto& [w, c] : evaluated) {
      if (c <= m) lo = std::max(lo, w);
      else up = std::min(up, w);
    }
    // Bisect on the count until [lo, up] holds this root alone and no fixed-end segment
    // frequency (no pole of K): then det K(omega) is continuous there and changes sign once,
    // because the eigenvalues of the exact K decrease monotonically with omega between poles.
    StiffnessInertia in_lo = lo > 0 ? inertia(lo) : StiffnessInertia{};
    StiffnessInertia in_up = inertia(up);
    while (up - lo > kRootRelativeTolerance * up) {
      if (lo > 0 && in_lo.clamped == in_up.clamped && in_lo.clamped + in_lo.negative == m &&
          in_up.clamped + in_up.negative == m + 1)
        break;
      const double mid = 0.5 * (lo + up);
      const StiffnessInertia in_mid = inertia(mid);
      evaluated.push_back({mid, in_mid.clamped + in_mid.negative});
      if (in_mid.clamped + in_mid.negative <= m) {
        lo = mid;
        in_lo = in_mid;
      } else {
        up = mid;
        in_up = in_mid;
      }
    }
    // Illinois (modified regula falsi) on det K scaled by its value at lo: bracketing, and
    // superlinear on this smooth, simple root.
    double f_lo = in_lo.det_sign, f_up = in_up.det_sign * std::exp(in_up.log_abs_det - in_lo.log_abs_det);
    const double log_ref = in_lo.log_abs_det;
    int side = 0;
    for (int it = 0; it < kMaxRefinementIterations && up - lo > kRootRelativeTolerance * up; ++it) {
      double w = (lo * f_up - up * f_lo) / (f_up - f_lo);
      if (!(w > lo && w < up)) w = 0.5 * (lo + up);
      const StiffnessInertia in_w = inertia(w);
      const double f_w = in_w.det_sign * std::exp(in_w.log_abs_det - log_ref);
      if (f_w == 0.0) {
        lo = up = w;
        break;
      }
      if ((f_w > 0) == (f_lo > 0)) {
        lo = w;
        f_lo = f_w;
        if (side == -1) f_up *= 0.5;
        side = -1;
      } else {
        up = w;
        f_up = f_w;
        if (side == 1) f_lo *= 0.5;
        side = 1;
      }
    }
    if (up - lo > kRootRelativeTolerance * up)
      throw ConvergenceError("natural frequency of mode " + std::to_string(m) + " (Illinois on det K)",
                             kRootRelativeTolerance, (up - lo) / up, kMaxRefinementIterations);
    omegas.push_back(0.5 * (lo + up));
  }

  // Mode shapes: null vectors of K(omega_n); a repeated root takes as many null vectors.
  for (std::size_t i = 0; i < omegas.size();) {
    std::size_t j = i + 1;
    while (j < omegas.size() && omegas[j] - omegas[i] < 1e-9 * omegas[i]) ++j;
    const Eigen::MatrixXd k = dynamicStiffness<double>(omegas[i], 1.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(k);
    if (es.info() != Eigen::Success)
      throw ConvergenceError("null vectors of the dynamic stiffness at mode " + std::to_string(i + 1) +
                             " (Eigen's self-adjoint solver)");
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int q = 0; q < n; ++q) order[static_cast<std::size_t>(q)] = q;
    std::sort(order.begin(), order.end(), [&](int p, int q) {
      return std::abs(es.eigenvalues()[p]) < std::abs(es.eigenvalues()[q]);
    });
    for (std::size_t g = i; g < j; ++g) {
      ChainMode m;
      m.omega_rad_s = omegas[g];
      m.nodal = es.eigenvectors().col(order[g - i]);
      for (std::size_t p = i; p < g; ++p) m.nodal -= massProduct(m, out[Field::kRigidModes + p]) * out[Field::kRigidModes + p].nodal;
      m.nodal /= std::sqrt(massProduct(m, m));
      // Sign convention: the largest nodal component is positive.
      Eigen::Index imax;
      m.nodal.cwiseAbs().maxCoeff(&imax);
      if (m.nodal[imax] < 0) m.nodal = -m.nodal;
      out.push_back(std::move(m));
    }
    i = j;
  }
  return out;
}

template <class Field>
Eigen::VectorXcd ContinuumChain<Field>::solve(double omega, double loss_factor, const Eigen::VectorXcd& f) const {
  const Eigen::MatrixXcd k = dynamicStiffness<Complex>(omega, Complex(1.0, loss_factor));
  return k.partialPivLu().solve(f);
}

template class ContinuumChain<TorsionField>;
template class ContinuumChain<BendingField>;
template Eigen::MatrixXd ContinuumChain<TorsionField>::dynamicStiffness<double>(double, double) const;
template Eigen::MatrixXcd ContinuumChain<TorsionField>::dynamicStiffness<Complex>(double, Complex) const;
template Eigen::MatrixXd ContinuumChain<BendingField>::dynamicStiffness<double>(double, double) const;
template Eigen::MatrixXcd ContinuumChain<BendingField>::dynamicStiffness<Complex>(double, Complex) const;
template ContinuumChain<TorsionField>::State<Complex> ContinuumChain<TorsionField>::state<Complex>(
    const Eigen::VectorXcd&, double, Complex, double) const;
template ContinuumChain<BendingField>::State<Complex> ContinuumChain<BendingField>::state<Complex>(
    const Eigen::VectorXcd&, double, Complex, double) const;

}  // namespace wheelset
