#pragma once
// Eigenvalues and Floquet multipliers as the continuations classify them.

#include <complex>
#include <vector>

#include "wheelset/continuation/dynamical_system.hpp"

namespace wheelset::continuation::detail {

using Complex = std::complex<double>;

/// Eigenvalues of a real matrix, decreasing real part (ConvergenceError if Eigen fails).
std::vector<Complex> sortedEigenvalues(const Matrix& a);
/// A complex (not real) eigenvalue: |Im| above round-off of its modulus.
bool isComplex(const Complex& z);
/// Eigenvalues with Re > 0 (all, real only, complex only: both members of a pair).
int countUnstable(const std::vector<Complex>& e);
int countUnstableReal(const std::vector<Complex>& e);
int countUnstableComplex(const std::vector<Complex>& e);
/// The element of e nearest z.
Complex nearest(const std::vector<Complex>& e, const Complex& z);

}  // namespace wheelset::continuation::detail
