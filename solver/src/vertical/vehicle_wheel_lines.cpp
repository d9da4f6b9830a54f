// The vehicle's wheel receptance on many frequency lines at once (VerticalVehicle::
// wheelReceptanceLines): the Woodbury route of vertical_vehicle.cpp, its sums and 2 x 2 algebra
// laid out as arrays over the lines so that the compiler vectorises them. Every line goes through
// this code, a single one included (wheelReceptance, receptance): the values do not depend on how
// many lines a call holds (the same IEEE operations per lane and in the scalar remainder; no
// FMA in this baseline x86-64 code).
#include <algorithm>
#include <cmath>

#include "vehicle_woodbury.hpp"
#include "wheelset/vertical/vertical_vehicle.hpp"

namespace wheelset {

using namespace woodbury_terms;

namespace {
// Lines per block: the sums (2 x 10 x 128 doubles) stay on the stack.
constexpr std::size_t kBlock = 128;
}  // namespace

void VerticalVehicle::wheelReceptanceLines(const double* omega, std::size_t n, Eigen::Matrix2cd* out) const {
  const int coordinates = static_cast<int>(diag_k_.size());
  if (coordinates > kMaxCoordinates) {
    for (std::size_t j = 0; j < n; ++j) out[j] = receptanceByElimination(omega[j]).wheels;
    return;
  }
  double s_re[kWheelPairs][kBlock], s_im[kWheelPairs][kBlock];
  double ok[kBlock];  // 1: every diagonal term large enough for this route (else elimination)
  for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
    const std::size_t len = std::min(kBlock, n - j0);
    const double* w = omega + j0;
    for (int p = 0; p < kWheelPairs; ++p)
      for (std::size_t j = 0; j < len; ++j) s_re[p][j] = s_im[p][j] = 0.0;
    for (std::size_t j = 0; j < len; ++j) ok[j] = 1.0;
    for (int i = 0; i < coordinates; ++i) {
      const double k = diag_k_[i], m = diag_m_[i], c = diag_c_[i];
      const double* pp = pair_products_.row(i).data();
      for (std::size_t j = 0; j < len; ++j) {
        const double w2 = w[j] * w[j];
        const double d_re = k - w2 * m, d_im = w[j] * c;
        ok[j] = std::abs(d_re) + std::abs(d_im) < kWoodburyMinDiagonal * (k + w2 * m) ? 0.0 : ok[j];
        const double inv_norm = 1.0 / (d_re * d_re + d_im * d_im);
        const double e_re = d_re * inv_norm, e_im = -d_im * inv_norm;  // e_i = 1 / d_i
#pragma GCC unroll 10
        for (int p = 0; p < kWheelPairs; ++p) {
          s_re[p][j] += pp[p] * e_re;
          s_im[p][j] += pp[p] * e_im;
        }
      }
    }
    for (std::size_t j = 0; j < len; ++j) {
      // Complex arithmetic written out: (a + ib)(c + id) = (ac - bd) + i(ad + bc).
      const double sc = k1_, sd = w[j] * c1_, s_norm = 1.0 / (sc * sc + sd * sd);
      const double is_re = sc * s_norm, is_im = -sd * s_norm;  // 1 / s
      const double t00r = s_re[kG0G0][j] + is_re, t00i = s_im[kG0G0][j] + is_im;
      const double t01r = s_re[kG0G1][j], t01i = s_im[kG0G1][j];
      const double t11r = s_re[kG1G1][j] + is_re, t11i = s_im[kG1G1][j] + is_im;
      const double det_r = (t00r * t11r - t00i * t11i) - (t01r * t01r - t01i * t01i);
      const double det_i = (t00r * t11i + t00i * t11r) - 2.0 * t01r * t01i;
      const double det_norm = 1.0 / (det_r * det_r + det_i * det_i);
      const double id_r = det_r * det_norm, id_i = -det_i * det_norm;  // 1 / det T^-1
      const double g00r = s_re[kG0W0][j], g00i = s_im[kG0W0][j], g01r = s_re[kG0W1][j], g01i = s_im[kG0W1][j];
      const double g10r = s_re[kG1W0][j], g10i = s_im[kG1W0][j], g11r = s_re[kG1W1][j], g11i = s_im[kG1W1][j];
      // T (G^T E W) = adj(T^-1) (G^T E W) / det.
      auto tg = [&](double ar, double ai, double br, double bi, double cr, double ci, double dr, double di, double& rr,
                    double& ri) {  // (a b - c d) / det
        const double xr = (ar * br - ai * bi) - (cr * dr - ci * di), xi = (ar * bi + ai * br) - (cr * di + ci * dr);
        rr = xr * id_r - xi * id_i;
        ri = xr * id_i + xi * id_r;
      };
      double tg00r, tg00i, tg01r, tg01i, tg10r, tg10i, tg11r, tg11i;
      tg(t11r, t11i, g00r, g00i, t01r, t01i, g10r, g10i, tg00r, tg00i);
      tg(t11r, t11i, g01r, g01i, t01r, t01i, g11r, g11i, tg01r, tg01i);
      tg(t00r, t00i, g10r, g10i, t01r, t01i, g00r, g00i, tg10r, tg10i);
      tg(t00r, t00i, g11r, g11i, t01r, t01i, g01r, g01i, tg11r, tg11i);
      // W^T Z^-1 W = W^T E W - (G^T E W)^T T (G^T E W), symmetric.
      auto entry = [&](int p, double ar, double ai, double br, double bi, double cr, double ci, double dr, double di) {
        const double xr = (ar * br - ai * bi) + (cr * dr - ci * di), xi = (ar * bi + ai * br) + (cr * di + ci * dr);
        return Complex(s_re[p][j] - xr, s_im[p][j] - xi);
      };
      Eigen::Matrix2cd& r = out[j0 + j];
      r(0, 0) = entry(kW0W0, g00r, g00i, tg00r, tg00i, g10r, g10i, tg10r, tg10i);
      r(0, 1) = entry(kW0W1, g00r, g00i, tg01r, tg01i, g10r, g10i, tg11r, tg11i);
      r(1, 1) = entry(kW1W1, g01r, g01i, tg01r, tg01i, g11r, g11i, tg11r, tg11i);
      r(1, 0) = r(0, 1);
    }
    for (std::size_t j = 0; j < len; ++j)
      if (ok[j] == 0.0) out[j0 + j] = receptanceByElimination(w[j]).wheels;
  }
}

}  // namespace wheelset
