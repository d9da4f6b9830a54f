// The drive's linearised response on many frequency lines at once (DriveFrequencyResponse::
// responseLines): the modal sum of DriveFrequencyResponse::response, laid out as arrays over the
// lines so that each mode's term vectorises across them (AVX2 where the machine has it).
#include <algorithm>
#include <numbers>

#include "wheelset/drive/drive_linear.hpp"

namespace wheelset {

namespace {

constexpr int kModes = 9;
// Lines per kernel call: the work arrays stay on the stack (about 34 KB).
constexpr std::size_t kBlock = 256;

struct ModalConstants {
  double lambda_re[kModes], lambda_im[kModes];
  double v1_re[kModes], v1_im[kModes], v2_re[kModes], v2_im[kModes];  // rows of V^-1 B
  double cv_re[kDriveOutputs][kModes], cv_im[kDriveOutputs][kModes];  // C V
  double d[kDriveOutputs][2];                                          // feed-through
};

// z_c = d_c1 q1 + d_c2 q2 + sum_k cv_ck (v1_k q1 + v2_k q2) / (i w - lambda_k) on len lines.
// Every array is its own (restrict), and each mode's constants are read into locals, so that the
// line loops vectorise.
__attribute__((target_clones("avx2", "default"))) void modalKernel(
    const ModalConstants& m, const double* __restrict__ w, const double* __restrict__ q1r,
    const double* __restrict__ q1i, const double* __restrict__ q2r, const double* __restrict__ q2i, std::size_t len,
    double (*__restrict__ zr)[kBlock], double (*__restrict__ zi)[kBlock]) {
  for (int c = 0; c < kDriveOutputs; ++c) {
    const double d1 = m.d[c][0], d2 = m.d[c][1];
    double* __restrict__ r = zr[c];
    double* __restrict__ i = zi[c];
    for (std::size_t n = 0; n < len; ++n) {
      r[n] = d1 * q1r[n] + d2 * q2r[n];
      i[n] = d1 * q1i[n] + d2 * q2i[n];
    }
  }
  double x_re[kBlock], x_im[kBlock];
  for (int k = 0; k < kModes; ++k) {
    const double re = -m.lambda_re[k], lambda_im = m.lambda_im[k];
    const double v1r = m.v1_re[k], v1i = m.v1_im[k], v2r = m.v2_re[k], v2i = m.v2_im[k];
    for (std::size_t n = 0; n < len; ++n) {
      // 1 / (i w - lambda) = (re - i im) / (re^2 + im^2).
      const double im = w[n] - lambda_im, den = re * re + im * im;
      const double inv_re = re / den, inv_im = -im / den;
      const double u_re = v1r * q1r[n] - v1i * q1i[n] + v2r * q2r[n] - v2i * q2i[n];
      const double u_im = v1r * q1i[n] + v1i * q1r[n] + v2r * q2i[n] + v2i * q2r[n];
      x_re[n] = u_re * inv_re - u_im * inv_im;
      x_im[n] = u_re * inv_im + u_im * inv_re;
    }
    for (int c = 0; c < kDriveOutputs; ++c) {
      const double cr = m.cv_re[c][k], ci = m.cv_im[c][k];
      double* __restrict__ r = zr[c];
      double* __restrict__ i = zi[c];
      for (std::size_t n = 0; n < len; ++n) {
        r[n] += cr * x_re[n] - ci * x_im[n];
        i[n] += cr * x_im[n] + ci * x_re[n];
      }
    }
  }
}

}  // namespace

void DriveFrequencyResponse::responseLines(const double* f_hz, const Complex* dq1, const Complex* dq2, std::size_t n,
                                           double scale, std::array<double, kDriveOutputs>& sum_norm,
                                           const std::array<Complex*, kDriveOutputs>& lines) const {
  sum_norm.fill(0.0);
  if (direct_) {  // no modal form: line by line
    for (std::size_t i = 0; i < n; ++i) {
      const auto z = response(f_hz[i], dq1[i], dq2[i]);
      for (int c = 0; c < kDriveOutputs; ++c) {
        const Complex zc = scale * z[c];
        if (lines[c]) lines[c][i] = zc;
        sum_norm[c] += std::norm(zc);
      }
    }
    return;
  }
  ModalConstants m;
  for (int k = 0; k < kModes; ++k) {
    m.lambda_re[k] = lambda_[k].real(), m.lambda_im[k] = lambda_[k].imag();
    m.v1_re[k] = vinv_b_(k, 0).real(), m.v1_im[k] = vinv_b_(k, 0).imag();
    m.v2_re[k] = vinv_b_(k, 1).real(), m.v2_im[k] = vinv_b_(k, 1).imag();
    for (int c = 0; c < kDriveOutputs; ++c) m.cv_re[c][k] = cv_(c, k).real(), m.cv_im[c][k] = cv_(c, k).imag();
  }
  for (int c = 0; c < kDriveOutputs; ++c) m.d[c][0] = d_(c, 0), m.d[c][1] = d_(c, 1);
  double w[kBlock], q1r[kBlock], q1i[kBlock], q2r[kBlock], q2i[kBlock], zr[kDriveOutputs][kBlock], zi[kDriveOutputs][kBlock];
  for (std::size_t i0 = 0; i0 < n; i0 += kBlock) {
    const std::size_t len = std::min(kBlock, n - i0);
    for (std::size_t j = 0; j < len; ++j) {
      w[j] = 2 * std::numbers::pi * f_hz[i0 + j];
      q1r[j] = dq1[i0 + j].real(), q1i[j] = dq1[i0 + j].imag();
      q2r[j] = dq2[i0 + j].real(), q2i[j] = dq2[i0 + j].imag();
    }
    modalKernel(m, w, q1r, q1i, q2r, q2i, len, zr, zi);
    for (int c = 0; c < kDriveOutputs; ++c)
      for (std::size_t j = 0; j < len; ++j) {
        const double re = scale * zr[c][j], im = scale * zi[c][j];
        if (lines[c]) lines[c][i0 + j] = Complex(re, im);
        sum_norm[c] += re * re + im * im;
      }
  }
}

}  // namespace wheelset
