#pragma once
// Linear response of the drive's outputs to a pulsating motor torque (the converter's torque
// harmonics, MODEL.md §5b), about a stationary regime on a fixed supply:
//   y' = A y + b_t dC,   z = C y + d_t dC,
// with A, C of the drive's linearisation (drive_linear.hpp), dC the torque pulsation at the motor
// shaft (N m), b_t = e_rotor / J_m (it acts in the rotor's equation) and d_t = i e_motor-torque (the
// electromagnetic torque output, referred to the wheelset, carries the pulsation itself).

#include <complex>
#include <Eigen/Core>

#include "wheelset/drive/drive_linear.hpp"

namespace wheelset {

class TorqueFrequencyResponse {
 public:
  TorqueFrequencyResponse(const DriveModel& m, const LinearDrive& lin);
  /// The outputs (drive_linear.hpp's order) per N m of shaft-torque pulsation at f (Hz).
  Eigen::Matrix<std::complex<double>, kDriveOutputs, 1> operator()(double f_hz) const;

 private:
  LinearDrive lin_;
  Eigen::Matrix<double, 9, 1> b_;
  Eigen::Matrix<double, kDriveOutputs, 1> d_;
};

}  // namespace wheelset
