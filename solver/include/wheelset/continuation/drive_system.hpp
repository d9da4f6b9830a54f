#pragma once
// The drive (drive_model.hpp) as a dynamical system for continuation: the 9 states of the
// fixed-speed model with constant wheel loads Q0, its exact Jacobian from dual numbers, and a
// family of models over the two parameters (any case field or parameter key, built by the
// case layer: case/bifurcation.hpp). Models are built once per parameter pair and cached, so the
// integrator's many evaluations at one parameter cost no rebuild.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "wheelset/continuation/dynamical_system.hpp"
#include "wheelset/drive/stationary_regime.hpp"

namespace wheelset::continuation {

/// The drive model at a pair of parameter values (e.g. the case with zeta_a = p1, mu_s = p2, its
/// operating point resolved). Must be deterministic and thread-safe.
using DriveFamily = std::function<DriveModel(const Parameters&)>;

class DriveSystem : public DynamicalSystem {
 public:
  /// `names`: the two parameters' names for reports ("" for an unused second one).
  DriveSystem(DriveFamily family, std::string primary_name, std::string secondary_name = "");

  int dimension() const override { return DriveModel::kStates; }
  Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian = nullptr) const override;
  /// Outputs: traction_force_n, coupling_torque_nm (at the wheelset), motor_torque_nm,
  /// creepage_wheel1, creepage_wheel2, wheel_twist_rad, rebound_m.
  std::vector<std::string> outputNames() const override;
  Vector outputs(const Vector& x, const Parameters& p) const override;
  std::string parameterName(int which) const override;
  std::vector<std::string> stateNames() const override;
  /// The sizes of a slip of 1 % of the running speed at the wheels (the creep law's scale of
  /// nonlinearity) in each state: rebound speed 0.01 V, rebound 0.01 V / omega_rebound, the modal
  /// velocities and rotor speed whose wheel (or crown) speed is that, their coordinates / omega.
  Vector stateScale(const Parameters& p) const override;

  /// The model at p (cached).
  std::shared_ptr<const DriveModel> model(const Parameters& p) const;

  static constexpr int kTractionForce = 0, kCouplingTorque = 1, kMotorTorque = 2, kCreepage1 = 3, kCreepage2 = 4,
                       kWheelTwist = 5, kRebound = 6;

 private:
  DriveFamily family_;
  std::string names_[2];
  std::uint64_t id_ = 0;  // unique per system: the key of the per-thread last-model cache
  mutable std::mutex mutex_;
  mutable std::map<std::pair<double, double>, std::shared_ptr<const DriveModel>> cache_;
  mutable std::vector<std::pair<double, double>> order_;  // insertion order, for eviction
};

/// The state of a stationary regime as a continuation vector.
Vector toVector(const DriveModel::State<double>& y);

}  // namespace wheelset::continuation
