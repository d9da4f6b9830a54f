#pragma once
// Linearisation of the drive about a stationary regime (MODEL.md §5, analyses 2 and 5):
//   y' = A y + B dQ,   z = C y + D dQ,
// with exact derivatives (forward-mode dual numbers through the same templated equations as
// the time-domain model), dQ the wheel-load variations and z the outputs
// [traction force T, motor torque at the wheelset i C_m, friction F_1, friction F_2,
//  coupling torque at the wheelset i T_a] (the coupling torque last, so the first four keep
// their indices).
// The damping of the drive comes from dF/ds, which changes sign at the adhesion limit.

#include <array>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <string>
#include <vector>

#include "wheelset/drive/stationary_regime.hpp"

namespace wheelset {

inline constexpr int kDriveOutputs = 5;
inline constexpr const char* kDriveOutputNames[kDriveOutputs] = {"traction_force", "motor_torque", "friction_wheel1",
                                                                   "friction_wheel2", "coupling_torque"};
inline constexpr const char* kDriveOutputUnits[kDriveOutputs] = {"N", "N*m", "N", "N", "N*m"};
inline constexpr int kMotorTorqueChannel = 1;
inline constexpr int kCouplingTorqueChannel = 4;

struct LinearDrive {
  Eigen::Matrix<double, 9, 9> a;
  Eigen::Matrix<double, 9, 2> b;
  Eigen::Matrix<double, kDriveOutputs, 9> c;
  Eigen::Matrix<double, kDriveOutputs, 2> d;
};
LinearDrive linearise(const DriveModel& m, const StationaryRegime& r);

enum class StabilityClass { kAsymptoticallyStable, kSimplyStable, kUnstable };
std::string_view toString(StabilityClass c);

struct DriveEigenmode {
  std::complex<double> eigenvalue;  // 1/s
  double frequency_hz = 0;          // |Im| / 2 pi
  double damping_ratio = 0;         // -Re / |lambda|
  std::string kind;  // dominant participation: rotor-shaft, torsion 1, torsion 2, rebound; real: rotor, rigid
  /// Shares (sum 1) of the eigenvector's kinetic energy in rotor + rigid rotation, torsion 1,
  /// torsion 2 and rebound: what `kind` is the largest of.
  std::array<double, 4> participation{};
};

struct StabilityResult {
  std::vector<DriveEigenmode> modes;  // one per eigenvalue, conjugates merged (Im >= 0 kept)
  StabilityClass classification;
  double max_real_part = 0;           // 1/s
  double max_real_part_frequency_hz = 0;  // frequency of that eigenvalue (0: a real eigenvalue)
  const DriveEigenmode* mode(const std::string& kind) const;  // first oscillatory mode of that kind
};
/// `critical_damping_ratio`: |Re lambda| at or below it times |lambda| (oscillatory modes) or
/// times the largest |lambda| (real modes) counts as zero real part.
StabilityResult linearStability(const DriveModel& m, const StationaryRegime& r, double critical_damping_ratio = 1e-7);
/// The same from a linearisation the caller already has (linearise(m, r)).
StabilityResult linearStability(const DriveModel& m, const LinearDrive& lin, double critical_damping_ratio = 1e-7);

/// Frequency response of the outputs to the wheel loads, H(f) = C (i w I - A)^-1 B + D, by
/// the eigen-decomposition of A (done once): each frequency costs O(states x outputs). If the
/// eigenvectors are ill-conditioned (A nearly defective), it falls back to a direct solve.
class DriveFrequencyResponse {
 public:
  explicit DriveFrequencyResponse(const LinearDrive& lin);
  /// H at f (Hz): outputs x 2 (wheel 1, wheel 2 load).
  Eigen::Matrix<std::complex<double>, kDriveOutputs, 2> operator()(double f_hz) const;
  /// H(f) [dq1, dq2]: the output lines for one pair of load lines, without forming H.
  Eigen::Matrix<std::complex<double>, kDriveOutputs, 1> response(double f_hz, std::complex<double> dq1,
                                                                 std::complex<double> dq2) const;
  /// The same on n lines at once (drive_response_lines.cpp): z = scale H(f_n) [dq1_n, dq2_n];
  /// lines[c] (when not null) receives output c's lines, sum_norm[c] the sum of |z_c|^2.
  void responseLines(const double* f_hz, const std::complex<double>* dq1, const std::complex<double>* dq2,
                     std::size_t n, double scale, std::array<double, kDriveOutputs>& sum_norm,
                     const std::array<std::complex<double>*, kDriveOutputs>& lines) const;
  /// The largest real part of A's eigenvalues (1/s), from the eigen-decomposition above: the
  /// regime's stability margin, linearStability's max_real_part (the same solve of the same A),
  /// at no extra cost. > 0: the regime is unstable and H describes no steady state.
  double maxRealPart() const { return lambda_.real().maxCoeff(); }

 private:
  Eigen::Matrix<std::complex<double>, kDriveOutputs, 9> cv_;
  Eigen::Matrix<std::complex<double>, 9, 2> vinv_b_;
  Eigen::Matrix<std::complex<double>, 9, 1> lambda_;
  Eigen::Matrix<double, kDriveOutputs, 2> d_;
  LinearDrive lin_;
  bool direct_ = false;  // A nearly defective: solve (i w I - A) x = B at every frequency instead
};

}  // namespace wheelset
