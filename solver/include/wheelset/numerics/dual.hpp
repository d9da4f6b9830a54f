#pragma once
// Forward-mode dual numbers with N derivative directions: the scalar the drive model is
// templated on when exact Jacobians are needed (linear stability, linearised response).
// Only the operations the models use are defined; each carries its exact derivative rule.

#include <Eigen/Core>
#include <cmath>

namespace wheelset {

template <int N>
struct Dual {
  using Grad = Eigen::Matrix<double, N, 1>;
  double v = 0.0;
  Grad d = Grad::Zero();

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants convert implicitly
  Dual(double value, const Grad& grad) : v(value), d(grad) {}
  /// The k-th independent variable with value x.
  static Dual variable(double x, int k) {
    Dual r(x);
    r.d[k] = 1.0;
    return r;
  }

  Dual& operator+=(const Dual& o) { v += o.v; d += o.d; return *this; }
  Dual& operator-=(const Dual& o) { v -= o.v; d -= o.d; return *this; }
  Dual& operator*=(const Dual& o) { d = d * o.v + o.d * v; v *= o.v; return *this; }
  Dual& operator/=(const Dual& o) { d = (d - o.d * (v / o.v)) / o.v; v /= o.v; return *this; }
};

template <int N> Dual<N> operator-(const Dual<N>& a) { return Dual<N>(-a.v, -a.d); }
template <int N> Dual<N> operator+(Dual<N> a, const Dual<N>& b) { return a += b; }
template <int N> Dual<N> operator-(Dual<N> a, const Dual<N>& b) { return a -= b; }
template <int N> Dual<N> operator*(Dual<N> a, const Dual<N>& b) { return a *= b; }
template <int N> Dual<N> operator/(Dual<N> a, const Dual<N>& b) { return a /= b; }
template <int N> Dual<N> operator+(Dual<N> a, double b) { a.v += b; return a; }
template <int N> Dual<N> operator+(double b, Dual<N> a) { a.v += b; return a; }
template <int N> Dual<N> operator-(Dual<N> a, double b) { a.v -= b; return a; }
template <int N> Dual<N> operator-(double b, const Dual<N>& a) { return Dual<N>(b - a.v, -a.d); }
template <int N> Dual<N> operator*(Dual<N> a, double b) { a.v *= b; a.d *= b; return a; }
template <int N> Dual<N> operator*(double b, Dual<N> a) { a.v *= b; a.d *= b; return a; }
template <int N> Dual<N> operator/(Dual<N> a, double b) { a.v /= b; a.d /= b; return a; }
template <int N> Dual<N> operator/(double b, const Dual<N>& a) { return Dual<N>(b / a.v, a.d * (-b / (a.v * a.v))); }
template <int N> bool operator<(const Dual<N>& a, const Dual<N>& b) { return a.v < b.v; }
template <int N> bool operator>(const Dual<N>& a, const Dual<N>& b) { return a.v > b.v; }

template <int N> Dual<N> exp(const Dual<N>& a) { const double e = std::exp(a.v); return Dual<N>(e, a.d * e); }
template <int N> Dual<N> abs(const Dual<N>& a) { return a.v < 0 ? -a : a; }
template <int N> Dual<N> atan(const Dual<N>& a) { return Dual<N>(std::atan(a.v), a.d / (1.0 + a.v * a.v)); }
template <int N> Dual<N> sqrt(const Dual<N>& a) { const double s = std::sqrt(a.v); return Dual<N>(s, a.d / (2.0 * s)); }
template <int N> Dual<N> pow(const Dual<N>& a, double p) {
  const double x = std::pow(a.v, p);
  return Dual<N>(x, a.d * (p * std::pow(a.v, p - 1.0)));
}

/// Value of a double or a dual number.
inline double valueOf(double x) { return x; }
template <int N> double valueOf(const Dual<N>& x) { return x.v; }

}  // namespace wheelset
