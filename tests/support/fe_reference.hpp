#pragma once
// Independent finite-element discretisations of the free wheelset, for cross-checking the
// exact (dynamic stiffness) models: linear shaft elements in torsion, Hermite cubic beam
// elements in bending, consistent mass matrices, rigid bodies lumped at mesh nodes placed
// exactly at their positions. Discretisation error falls as h^2 (torsion) and h^4 (bending).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace wheelset::test {

struct FeBody {
  double x_m;
  double inertia;         // torsion: J; bending: mass M
  double rotary = 0.0;    // bending only: rotary inertia about a diameter
};

/// Mesh of [0, l] with nodes at every body and `per_unit_length` elements per metre otherwise.
inline std::vector<double> feMesh(double l, const std::vector<FeBody>& bodies, int elements) {
  std::vector<double> keys = {0.0, l};
  for (const auto& b : bodies) keys.push_back(b.x_m);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
             keys.end());
  std::vector<double> x;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::round(elements * (keys[i + 1] - keys[i]) / l)));
    for (int k = 0; k < n; ++k) x.push_back(keys[i] + (keys[i + 1] - keys[i]) * k / n);
  }
  x.push_back(l);
  return x;
}

inline int nodeIndex(const std::vector<double>& x, double at) {
  int best = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i] - at) < std::abs(x[best] - at)) best = static_cast<int>(i);
  return best;
}

/// Sorted natural frequencies (Hz) of the generalised eigenproblem K v = w^2 M v.
inline std::vector<double> feFrequencies(const Eigen::MatrixXd& k, const Eigen::MatrixXd& m) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m, Eigen::EigenvaluesOnly);
  std::vector<double> f;
  for (int i = 0; i < es.eigenvalues().size(); ++i)
    f.push_back(std::sqrt(std::max(0.0, es.eigenvalues()[i])) / (2.0 * std::numbers::pi));
  return f;
}

/// Torsion: stiffness S = G Ip (N m^2), inertia mu = rho Ip (kg m).
inline std::vector<double> feTorsionFrequencies(double l, double stiffness, double mu,
                                                const std::vector<FeBody>& bodies, int elements) {
  const auto x = feMesh(l, bodies, elements);
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n), m = Eigen::MatrixXd::Zero(n, n);
  for (int e = 0; e + 1 < n; ++e) {
    const double h = x[e + 1] - x[e];
    Eigen::Matrix2d ke, me;
    ke << 1, -1, -1, 1;
    me << 2, 1, 1, 2;
    k.block<2, 2>(e, e) += stiffness / h * ke;
    m.block<2, 2>(e, e) += mu * h / 6.0 * me;
  }
  for (const auto& b : bodies) m(nodeIndex(x, b.x_m), nodeIndex(x, b.x_m)) += b.inertia;
  return feFrequencies(k, m);
}

/// Bending: EI (N m^2), mu = rho A (kg/m); DOFs (w, w') per node.
inline std::vector<double> feBendingFrequencies(double l, double ei, double mu, const std::vector<FeBody>& bodies,
                                                int elements) {
  const auto x = feMesh(l, bodies, elements);
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(2 * n, 2 * n), m = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (int e = 0; e + 1 < n; ++e) {
    const double h = x[e + 1] - x[e];
    Eigen::Matrix4d ke, me;
    ke << 12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h, -12, -6 * h, 12, -6 * h, 6 * h, 2 * h * h,
        -6 * h, 4 * h * h;
    me << 156, 22 * h, 54, -13 * h, 22 * h, 4 * h * h, 13 * h, -3 * h * h, 54, 13 * h, 156, -22 * h, -13 * h,
        -3 * h * h, -22 * h, 4 * h * h;
    k.block<4, 4>(2 * e, 2 * e) += ei / (h * h * h) * ke;
    m.block<4, 4>(2 * e, 2 * e) += mu * h / 420.0 * me;
  }
  for (const auto& b : bodies) {
    const int i = nodeIndex(x, b.x_m);
    m(2 * i, 2 * i) += b.inertia;
    m(2 * i + 1, 2 * i + 1) += b.rotary;
  }
  return feFrequencies(k, m);
}

}  // namespace wheelset::test
