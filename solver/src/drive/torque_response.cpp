#include "wheelset/drive/torque_response.hpp"

#include <Eigen/LU>
#include <numbers>

namespace wheelset {

TorqueFrequencyResponse::TorqueFrequencyResponse(const DriveModel& m, const LinearDrive& lin) : lin_(lin) {
  b_.setZero();
  b_[DriveModel::kRotorSpeed] = 1.0 / m.drive().rotor_inertia_kgm2;
  d_.setZero();
  d_[kMotorTorqueChannel] = m.gearRatio();
}

Eigen::Matrix<std::complex<double>, kDriveOutputs, 1> TorqueFrequencyResponse::operator()(double f_hz) const {
  using M9 = Eigen::Matrix<std::complex<double>, 9, 9>;
  const M9 z = std::complex<double>(0.0, 2 * std::numbers::pi * f_hz) * M9::Identity() - lin_.a.cast<std::complex<double>>();
  const Eigen::Matrix<std::complex<double>, 9, 1> x = z.partialPivLu().solve(b_.cast<std::complex<double>>());
  return lin_.c.cast<std::complex<double>>() * x + d_.cast<std::complex<double>>();
}

}  // namespace wheelset
