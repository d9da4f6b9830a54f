// First Lyapunov coefficient at a Hopf point (Kuznetsov, Elements of Applied Bifurcation Theory,
// 3rd ed., eq. (3.20)): with A q = i w q, A' p = -i w p, <p, q> = p^H q = 1, |q| = 1,
//   l1 = Re[ <p, C(q,q,q̄)> - 2 <p, B(q, A^-1 B(q,q̄))> + <p, B(q̄, (2iw - A)^-1 B(q,q))> ] / (2 w).
// B and C, the second and third derivatives of f, come from central differences of the exact
// Jacobian along real directions, extended to complex arguments by multilinearity.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "wheelset/continuation/equilibrium_continuation.hpp"
#include "wheelset/numerics/scalar_root.hpp"

namespace wheelset::continuation {

namespace {

using Complex = std::complex<double>;
using CVector = Eigen::VectorXcd;
using CMatrix = Eigen::MatrixXcd;

// Relative sizes of the difference steps in scaled units: central differences of the Jacobian
// carry O(h^2) truncation against round-off eps/h (B) and eps/h^2 (C).
constexpr double kSecondDerivativeStep = 1e-4;
constexpr double kThirdDerivativeStep = 1e-3;

class Derivatives {
 public:
  Derivatives(const DynamicalSystem& s, const Vector& x, const Parameters& p)
      : s_(s), x_(x), p_(p), scale_(s.stateScale(p)) {}

  Vector b(const Vector& u, const Vector& v) const {
    const double h = kSecondDerivativeStep / scaled(u);
    return (jacobian(x_ + h * u) - jacobian(x_ - h * u)) * v / (2 * h);
  }
  Vector c(const Vector& u, const Vector& v, const Vector& w) const {
    const double h = kThirdDerivativeStep / std::max(scaled(u), scaled(v));
    return (jacobian(x_ + h * (u + v)) - jacobian(x_ + h * (u - v)) - jacobian(x_ - h * (u - v)) +
            jacobian(x_ - h * (u + v))) *
           w / (4 * h * h);
  }
  CVector b(const CVector& u, const CVector& v) const {
    CVector out = CVector::Zero(u.size());
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const Vector ui = i ? Vector(u.imag()) : Vector(u.real()), vj = j ? Vector(v.imag()) : Vector(v.real());
        if (ui.isZero(0) || vj.isZero(0)) continue;
        out += factor(i + j) * b(ui, vj).cast<Complex>();
      }
    return out;
  }
  CVector c(const CVector& u, const CVector& v, const CVector& w) const {
    CVector out = CVector::Zero(u.size());
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) {
          const Vector ui = i ? Vector(u.imag()) : Vector(u.real()), vj = j ? Vector(v.imag()) : Vector(v.real()),
                       wk = k ? Vector(w.imag()) : Vector(w.real());
          if (ui.isZero(0) || vj.isZero(0) || wk.isZero(0)) continue;
          out += factor(i + j + k) * c(ui, vj, wk).cast<Complex>();
        }
    return out;
  }

 private:
  const DynamicalSystem& s_;
  Vector x_;
  Parameters p_;
  Vector scale_;
  Matrix jacobian(const Vector& x) const {
    Matrix j;
    (void)s_.rhs(x, p_, &j);
    return j;
  }
  double scaled(const Vector& u) const { return std::max(u.cwiseQuotient(scale_).cwiseAbs().maxCoeff(), 1e-300); }
  static Complex factor(int powers_of_i) {
    static const Complex f[4] = {1.0, Complex(0, 1), -1.0, Complex(0, -1)};
    return f[powers_of_i % 4];
  }
};

CVector eigenvectorNear(const Matrix& a, Complex target) {
  Eigen::EigenSolver<Matrix> es(a, true);
  if (es.info() != Eigen::Success) throw ConvergenceError("eigenvectors at the Hopf point (Eigen's QR iteration)");
  int best = 0;
  for (int k = 1; k < es.eigenvalues().size(); ++k)
    if (std::abs(es.eigenvalues()[k] - target) < std::abs(es.eigenvalues()[best] - target)) best = k;
  return es.eigenvectors().col(best);
}

}  // namespace

double firstLyapunovCoefficient(const DynamicalSystem& s, const Vector& x, const Parameters& p, double omega,
                                Vector* q_re, Vector* q_im) {
  Matrix a;
  (void)s.rhs(x, p, &a);
  const int n = static_cast<int>(x.size());
  const Complex iw(0, omega);
  CVector q = eigenvectorNear(a, iw);
  q /= q.norm();
  CVector pv = eigenvectorNear(a.transpose(), -iw);
  pv /= std::conj(pv.dot(q));  // Eigen's dot conjugates the first: p^H q = 1
  const Derivatives d(s, x, p);
  const CVector qb = q.conjugate();
  const CVector b_qqb = d.b(q, qb);
  const CVector b_qq = d.b(q, q);
  const CMatrix ac = a.cast<Complex>();
  const CVector h11 = ac.partialPivLu().solve(b_qqb);
  const CVector h20 = (iw * 2.0 * CMatrix::Identity(n, n) - ac).partialPivLu().solve(b_qq);
  const Complex sum = pv.dot(d.c(q, q, qb)) - 2.0 * pv.dot(d.b(q, h11)) + pv.dot(d.b(qb, h20));
  if (q_re) *q_re = q.real();
  if (q_im) *q_im = q.imag();
  return sum.real() / (2 * omega);
}

}  // namespace wheelset::continuation
