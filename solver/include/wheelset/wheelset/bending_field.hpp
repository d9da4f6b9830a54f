#pragma once
// Euler–Bernoulli bending of a uniform beam, for ContinuumChain: EI w'''' = mu omega^2 w,
// EI in N m^2, mu = rho A in kg/m. State y = [w, w', w'', w'''], two DOFs per node (w, psi = w').
// The transfer matrix uses the Krylov–Duncan functions written as power series in
// lambda = mu omega^2 / EI, which are entire in lambda: no conditioning loss as omega -> 0 and,
// for real lambda > 0, all terms positive (no cancellation). The models limit the frequency
// to 20 kHz (kMaxAxleFrequencyHz), where beta L < 10 on the chain's segments; far above it
// (beta L ~ 40) the segment matrices become singular in double precision.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

namespace wheelset {

struct BendingField {
  static constexpr int kDofPerNode = 2;
  static constexpr int kRigidModes = 2;
  struct Section {
    double stiffness;           // EI, N m^2
    double inertia_per_length;  // rho A, kg/m
  };

  /// s_j(x) = sum_n lambda^n x^(4n+j) / (4n+j)!, j = 0..3.
  template <class S>
  static std::array<S, 4> krylov(S lambda, double x) {
    std::array<S, 4> out{};
    const S z = lambda * std::pow(x, 4);
    double x_pow = 1.0, fact = 1.0;
    for (int j = 0; j < 4; ++j) {
      if (j > 0) {
        x_pow *= x;
        fact *= j;
      }
      S term = S(x_pow / fact);
      S sum = term;
      for (int n = 0; n < 400; ++n) {
        const double d = (4.0 * n + j + 1) * (4.0 * n + j + 2) * (4.0 * n + j + 3) * (4.0 * n + j + 4);
        term *= z / d;
        sum += term;
        if (std::abs(term) <= 1e-17 * std::abs(sum)) break;
      }
      out[j] = sum;
    }
    return out;
  }

  /// Transfer matrix of the state over a length x at circular frequency omega.
  template <class S>
  static Eigen::Matrix<S, 4, 4> transfer(const Section& sec, S stiffness_factor, double omega,
                                         double x) {
    const S lambda = sec.inertia_per_length * omega * omega / (sec.stiffness * stiffness_factor);
    const auto s = krylov(lambda, x);
    Eigen::Matrix<S, 4, 4> t;
    t << s[0], s[1], s[2], s[3],
         lambda * s[3], s[0], s[1], s[2],
         lambda * s[2], lambda * s[3], s[0], s[1],
         lambda * s[1], lambda * s[2], lambda * s[3], s[0];
    return t;
  }

  /// Generalised end forces (conjugate to w, psi at each end) from the end states, by virtual
  /// work: left (EI w''', -EI w''), right (-EI w''', EI w'').
  template <class S>
  static Eigen::Matrix<S, 2, 4> forceLeft(const Section& sec, S stiffness_factor) {
    const S ei = sec.stiffness * stiffness_factor;
    Eigen::Matrix<S, 2, 4> q = Eigen::Matrix<S, 2, 4>::Zero();
    q(0, 3) = ei;
    q(1, 2) = -ei;
    return q;
  }
  template <class S>
  static Eigen::Matrix<S, 2, 4> forceRight(const Section& sec, S stiffness_factor) {
    return -forceLeft(sec, stiffness_factor);
  }

  /// Clamped–clamped natural frequencies of the segment strictly below omega (Williams &
  /// Wittrick 1970): J0 = i - (1 - (-1)^i sgn(1 - cosh(bL) cos(bL))) / 2, i = floor(bL / pi).
  static int clampedModesBelow(const Section& sec, double omega, double length) {
    const double bl = std::pow(sec.inertia_per_length * omega * omega / sec.stiffness, 0.25) * length;
    const int i = static_cast<int>(std::floor(bl / std::numbers::pi));
    const double g = 1.0 - std::cosh(bl) * std::cos(bl);
    const int sgn = (g > 0) - (g < 0);
    const int parity = (i % 2 == 0) ? 1 : -1;
    return i - (1 - parity * sgn) / 2;
  }

  /// Rigid modes: r = 0 bounce (w = 1), r = 1 rotation about x = 0 (w = x, psi = 1).
  static Eigen::Matrix<double, 4, 1> rigidState(int r, double x) {
    if (r == 0) return {1.0, 0.0, 0.0, 0.0};
    return {x, 1.0, 0.0, 0.0};
  }
};

}  // namespace wheelset
