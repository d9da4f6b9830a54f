#include "spectrum.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "wheelset/numerics/scalar_root.hpp"

namespace wheelset::continuation::detail {

namespace {
// Relative size of an imaginary or real part that counts as zero: the eigenvalues of a
// well-scaled real matrix are good to a few hundred ulp of their modulus.
constexpr double kZeroPart = 1e-10;
}  // namespace

std::vector<Complex> sortedEigenvalues(const Matrix& a) {
  Eigen::EigenSolver<Matrix> es(a, false);
  if (es.info() != Eigen::Success) throw ConvergenceError("eigenvalues of the Jacobian (Eigen's QR iteration)");
  std::vector<Complex> e(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  std::sort(e.begin(), e.end(), [](const Complex& x, const Complex& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return e;
}

bool isComplex(const Complex& z) { return std::abs(z.imag()) > kZeroPart * (1.0 + std::abs(z)); }

namespace {
bool positive(const Complex& z) { return z.real() > kZeroPart * (1.0 + std::abs(z)); }
}  // namespace

int countUnstable(const std::vector<Complex>& e) {
  return static_cast<int>(std::count_if(e.begin(), e.end(), positive));
}
int countUnstableReal(const std::vector<Complex>& e) {
  return static_cast<int>(std::count_if(e.begin(), e.end(), [](const Complex& z) { return positive(z) && !isComplex(z); }));
}
int countUnstableComplex(const std::vector<Complex>& e) {
  return static_cast<int>(std::count_if(e.begin(), e.end(), [](const Complex& z) { return positive(z) && isComplex(z); }));
}

Complex nearest(const std::vector<Complex>& e, const Complex& z) {
  Complex best = e.front();
  for (const auto& x : e)
    if (std::abs(x - z) < std::abs(best - z)) best = x;
  return best;
}

}  // namespace wheelset::continuation::detail
