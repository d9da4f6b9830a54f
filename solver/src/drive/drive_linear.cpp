#include "wheelset/drive/drive_linear.hpp"

#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

#include <cmath>
#include <numbers>

#include "wheelset/numerics/dual.hpp"

namespace wheelset {

using std::numbers::pi;

LinearDrive linearise(const DriveModel& m, const StationaryRegime& r) {
  using D = Dual<11>;  // 9 states + 2 wheel loads
  DriveModel::State<D> y;
  for (int k = 0; k < 9; ++k) y[k] = D::variable(r.state[k], k);
  const D q1 = D::variable(m.staticLoad(), 9), q2 = D::variable(m.staticLoad(), 10);
  const DriveModel::State<D> dy = m.derivative(y, q1, q2);
  const auto out = m.outputs(y, q1, q2);
  const D z[kDriveOutputs] = {out.traction_force_n, out.motor_torque_wheelset, out.friction1_n, out.friction2_n,
                              out.coupling_torque_wheelset};
  LinearDrive lin;
  for (int k = 0; k < 9; ++k) {
    lin.a.row(k) = dy[k].d.head<9>().transpose();
    lin.b.row(k) = dy[k].d.tail<2>().transpose();
  }
  for (int k = 0; k < kDriveOutputs; ++k) {
    lin.c.row(k) = z[k].d.head<9>().transpose();
    lin.d.row(k) = z[k].d.tail<2>().transpose();
  }
  return lin;
}

std::string_view toString(StabilityClass c) {
  switch (c) {
    case StabilityClass::kAsymptoticallyStable: return "asymptotically stable";
    case StabilityClass::kSimplyStable: return "simply stable";
    case StabilityClass::kUnstable: return "unstable";
  }
  return "?";
}

const DriveEigenmode* StabilityResult::mode(const std::string& kind) const {
  for (const auto& m : modes)
    if (m.kind == kind && m.eigenvalue.imag() > 0) return &m;
  return nullptr;
}

namespace {

// Dominant participation of an eigenvector, by the kinetic energy of its velocity components.
// The rotor and the rigid wheelset rotation form one oscillation against the coupling (the
// "rotor-shaft" mode); without an imaginary part they are slip-like real modes.
std::string classify(const DriveModel& m, const Eigen::Matrix<std::complex<double>, 9, 1>& v, bool oscillatory,
                     std::array<double, 4>& share) {
  const double rotor = m.drive().rotor_inertia_kgm2 * std::norm(v[DriveModel::kRotorSpeed]);
  const double rigid = std::norm(v[DriveModel::kV0]);
  const double e[4] = {rotor + rigid, std::norm(v[DriveModel::kV1]), std::norm(v[DriveModel::kV2]),
                       m.drive().wheelset_mass_kg * std::norm(v[DriveModel::kReboundSpeed])};
  const double total = e[0] + e[1] + e[2] + e[3];
  for (int k = 0; k < 4; ++k) share[k] = total > 0 ? e[k] / total : 0.0;
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (e[k] > e[best]) best = k;
  if (best == 0) return oscillatory ? "rotor-shaft" : (rotor > rigid ? "rotor" : "rigid");
  const char* names[4] = {"", "torsion 1", "torsion 2", "rebound"};
  return names[best];
}

}  // namespace

StabilityResult linearStability(const DriveModel& m, const StationaryRegime& r, double critical) {
  return linearStability(m, linearise(m, r), critical);
}

StabilityResult linearStability(const DriveModel& m, const LinearDrive& lin, double critical) {
  Eigen::EigenSolver<Eigen::Matrix<double, 9, 9>> es(lin.a);
  if (es.info() != Eigen::Success) throw ConvergenceError("eigenvalues of the linearised drive (Eigen's QR iteration)");
  for (int k = 0; k < 9; ++k) {
    requireFiniteResult("eigenvalue " + std::to_string(k) + " real part", es.eigenvalues()[k].real(), "of the linearised drive");
    requireFiniteResult("eigenvalue " + std::to_string(k) + " imaginary part", es.eigenvalues()[k].imag(), "of the linearised drive");
  }
  StabilityResult out;
  out.max_real_part = -1e300;
  // "Zero real part": relative to the largest eigenvalue, so that a real eigenvalue passing
  // through zero (a fold) is recognised too.
  const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
  bool any_unstable = false, any_critical = false;
  for (int k = 0; k < 9; ++k) {
    const std::complex<double> l = es.eigenvalues()[k];
    if (l.imag() < 0) continue;  // conjugate of a kept one
    DriveEigenmode mode;
    mode.eigenvalue = l;
    mode.frequency_hz = l.imag() / (2 * pi);
    mode.damping_ratio = std::abs(l) > 0 ? -l.real() / std::abs(l) : 0.0;
    mode.kind = classify(m, es.eigenvectors().col(k), l.imag() > 0, mode.participation);
    if (l.real() > out.max_real_part) {
      out.max_real_part = l.real();
      out.max_real_part_frequency_hz = l.imag() / (2 * pi);
    }
    const double critical_real = l.imag() > 0 ? critical * std::abs(l) : critical * scale;
    if (std::abs(l.real()) <= critical_real) any_critical = true;
    else if (l.real() > 0) any_unstable = true;
    out.modes.push_back(mode);
  }
  std::sort(out.modes.begin(), out.modes.end(),
            [](const auto& a, const auto& b) { return std::abs(a.eigenvalue) < std::abs(b.eigenvalue); });
  out.classification = any_unstable   ? StabilityClass::kUnstable
                       : any_critical ? StabilityClass::kSimplyStable
                                      : StabilityClass::kAsymptoticallyStable;
  return out;
}

namespace {

Eigen::Matrix<std::complex<double>, kDriveOutputs, 2> directResponse(const LinearDrive& lin, double f_hz) {
  const Eigen::Matrix<std::complex<double>, 9, 9> z =
      std::complex<double>(0.0, 2 * pi * f_hz) * Eigen::Matrix<std::complex<double>, 9, 9>::Identity() -
      lin.a.cast<std::complex<double>>();
  return lin.c.cast<std::complex<double>>() * z.partialPivLu().solve(lin.b.cast<std::complex<double>>()) +
         lin.d.cast<std::complex<double>>();
}

}  // namespace

DriveFrequencyResponse::DriveFrequencyResponse(const LinearDrive& lin) : d_(lin.d), lin_(lin) {
  Eigen::EigenSolver<Eigen::Matrix<double, 9, 9>> es(lin.a);
  if (es.info() != Eigen::Success)
    throw ConvergenceError("eigen-decomposition of the linearised drive for its frequency response (Eigen's QR iteration)");
  const Eigen::Matrix<std::complex<double>, 9, 9> v = es.eigenvectors();
  lambda_ = es.eigenvalues();
  cv_ = lin.c.cast<std::complex<double>>() * v;
  vinv_b_ = v.partialPivLu().solve(lin.b.cast<std::complex<double>>());
  // Check the modal route against a direct solve at two frequencies.
  constexpr double kModalRouteRelTol = 1e-8;  // well-conditioned eigenvectors reproduce it to ~1e-12
  for (double f : {7.0, 130.0}) {
    const auto ref = directResponse(lin, f);
    direct_ = false;
    if ((operator()(f) - ref).norm() > kModalRouteRelTol * ref.norm()) {
      direct_ = true;
      break;
    }
  }
}

Eigen::Matrix<std::complex<double>, kDriveOutputs, 2> DriveFrequencyResponse::operator()(double f_hz) const {
  if (direct_) return directResponse(lin_, f_hz);
  const std::complex<double> iw(0.0, 2 * pi * f_hz);
  Eigen::Matrix<std::complex<double>, 9, 2> x;
  for (int k = 0; k < 9; ++k) x.row(k) = vinv_b_.row(k) / (iw - lambda_[k]);
  return cv_ * x + d_.cast<std::complex<double>>();
}

Eigen::Matrix<std::complex<double>, kDriveOutputs, 1> DriveFrequencyResponse::response(double f_hz,
                                                                                       std::complex<double> dq1,
                                                                                       std::complex<double> dq2) const {
  if (direct_) return directResponse(lin_, f_hz) * Eigen::Vector2cd(dq1, dq2);
  const double w = 2 * pi * f_hz;
  Eigen::Matrix<std::complex<double>, kDriveOutputs, 1> z;
  for (int c = 0; c < kDriveOutputs; ++c) z[c] = d_(c, 0) * dq1 + d_(c, 1) * dq2;
  for (int k = 0; k < 9; ++k) {
    // 1 / (i w - lambda) without the overhead of the general complex division.
    const double re = -lambda_[k].real(), im = w - lambda_[k].imag(), den = re * re + im * im;
    const std::complex<double> xk = (vinv_b_(k, 0) * dq1 + vinv_b_(k, 1) * dq2) * std::complex<double>(re / den, -im / den);
    for (int c = 0; c < kDriveOutputs; ++c) z[c] += cv_(c, k) * xk;
  }
  return z;
}

}  // namespace wheelset
