#pragma once
// Torsion of a uniform circular shaft, for ContinuumChain: S theta'' + mu omega^2 theta = 0,
// S = G Ip (N m^2/rad), mu = rho Ip (kg m). State y = [theta, theta'], one DOF per node.
// Stiffness may be complex, S (1 + i eta), for hysteretic damping.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace wheelset {

struct TorsionField {
  static constexpr int kDofPerNode = 1;
  static constexpr int kRigidModes = 1;
  struct Section {
    double stiffness;           // G Ip, N m^2 / rad
    double inertia_per_length;  // rho Ip, kg m
  };

  /// Transfer matrix of the state over a length x at circular frequency omega:
  /// theta(x) = theta0 cos kx + theta0' sin(kx)/k, k = omega sqrt(mu / S).
  template <class S>
  static Eigen::Matrix<S, 2, 2> transfer(const Section& sec, S stiffness_factor, double omega,
                                         double x) {
    const S k = omega * std::sqrt(S(sec.inertia_per_length) / (sec.stiffness * stiffness_factor));
    const S c = std::cos(k * x);
    const S s = std::sin(k * x);
    const S s_over_k = (std::abs(k) * x < 1e-8) ? S(x) : s / k;
    Eigen::Matrix<S, 2, 2> t;
    t << c, s_over_k, -k * s, c;
    return t;
  }

  /// Generalised end forces (torques applied to the segment) from the end states:
  /// f_left = -S theta'(0), f_right = +S theta'(L) (virtual work of the segment).
  template <class S>
  static Eigen::Matrix<S, 1, 2> forceLeft(const Section& sec, S stiffness_factor) {
    return Eigen::Matrix<S, 1, 2>(S(0), -sec.stiffness * stiffness_factor);
  }
  template <class S>
  static Eigen::Matrix<S, 1, 2> forceRight(const Section& sec, S stiffness_factor) {
    return Eigen::Matrix<S, 1, 2>(S(0), sec.stiffness * stiffness_factor);
  }

  /// Natural frequencies of the segment with both ends fixed that lie strictly below omega
  /// (the J0 term of the Wittrick–Williams count): n pi / L < k.
  static int clampedModesBelow(const Section& sec, double omega, double length) {
    const double kl = omega * std::sqrt(sec.inertia_per_length / sec.stiffness) * length;
    return std::max(0, static_cast<int>(std::ceil(kl / std::numbers::pi)) - 1);
  }

  /// State of rigid mode r at x (rotation of the whole shaft).
  static Eigen::Matrix<double, 2, 1> rigidState(int /*r*/, double /*x*/) { return {1.0, 0.0}; }
};

}  // namespace wheelset
