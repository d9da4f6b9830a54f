#include "wheelset/continuation/drive_system.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "wheelset/numerics/dual.hpp"

namespace wheelset::continuation {

namespace {
// Models kept: a branch point's Newton iterations and parameter differences use a handful of
// parameter values at a time; 64 covers them and the parallel evaluations of a fold curve.
constexpr std::size_t kCachedModels = 64;
}  // namespace

DriveSystem::DriveSystem(DriveFamily family, std::string primary_name, std::string secondary_name)
    : family_(std::move(family)), names_{std::move(primary_name), std::move(secondary_name)} {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
}

std::shared_ptr<const DriveModel> DriveSystem::model(const Parameters& p) const {
  const std::pair<double, double> key{p.primary, p.secondary};
  // The integrator asks for the same model thousands of times in a row: remember the last one
  // per thread (this system's, at these parameters) before taking the lock.
  struct Last {
    std::uint64_t owner = 0;  // the system's id, not its address: a new system may reuse that
    std::pair<double, double> key;
    std::shared_ptr<const DriveModel> model;
  };
  thread_local Last last;
  if (last.owner == id_ && last.key == key && last.model) return last.model;
  auto remember = [&](std::shared_ptr<const DriveModel> m) {
    last = Last{id_, key, m};
    return m;
  };
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) return remember(it->second);
  }
  auto m = std::make_shared<const DriveModel>(family_(p));  // built outside the lock
  std::lock_guard<std::mutex> lock(mutex_);
  if (cache_.emplace(key, m).second) {
    order_.push_back(key);
    if (order_.size() > kCachedModels) {
      cache_.erase(order_.front());
      order_.erase(order_.begin());
    }
  }
  return remember(m);
}

// flatten: GCC 12 leaves the dual numbers' operators out of line in the model's expressions (an
// 80-byte value copied in and out per operation); inlined here, the same operations in the same
// order (bit-identical results) take a tenth off a cycle branch, whose variational RK4 steps call
// this four times each.
__attribute__((flatten)) Vector DriveSystem::rhs(const Vector& x, const Parameters& p, Matrix* jacobian) const {
  const auto m = model(p);
  const PolachCreepModel::LoadTerms& q0 = m->staticLoadTerms();
  if (!jacobian) {
    const DriveModel::State<double> y = x;
    return m->derivativeAtLoads<double>(y, q0, q0);
  }
  using D = Dual<DriveModel::kStates>;
  DriveModel::State<D> y;
  for (int k = 0; k < DriveModel::kStates; ++k) y[k] = D::variable(x[k], k);
  const DriveModel::State<D> dy = m->derivativeAtLoads<D>(y, q0, q0);
  Vector f(DriveModel::kStates);
  jacobian->resize(DriveModel::kStates, DriveModel::kStates);
  for (int k = 0; k < DriveModel::kStates; ++k) {
    f[k] = dy[k].v;
    jacobian->row(k) = dy[k].d.transpose();
  }
  return f;
}

std::vector<std::string> DriveSystem::outputNames() const {
  return {"traction_force_n", "coupling_torque_nm", "motor_torque_nm", "creepage_wheel1",
          "creepage_wheel2",  "wheel_twist_rad",    "rebound_m"};
}

Vector DriveSystem::outputs(const Vector& x, const Parameters& p) const {
  const auto m = model(p);
  const double q0 = m->staticLoad();
  const DriveModel::State<double> y = x;
  const auto o = m->outputs<double>(y, q0, q0);
  Vector out(7);
  out << o.traction_force_n, o.coupling_torque_wheelset, o.motor_torque_wheelset, o.creepage1, o.creepage2,
      m->wheelTwist(y), y[DriveModel::kRebound];
  return out;
}

std::string DriveSystem::parameterName(int which) const { return names_[which == 0 ? 0 : 1]; }

std::vector<std::string> DriveSystem::stateNames() const {
  return {"twist_rad", "rotor_speed_rad_s", "q1", "q2", "v0", "v1", "v2", "rebound_m", "rebound_speed_m_s"};
}

Vector DriveSystem::stateScale(const Parameters& p) const {
  const auto m = model(p);
  constexpr double kSlipFraction = 0.01;  // a creepage of 1 %: about the adhesion limit's
  const double w = kSlipFraction * m->speed(), r = m->wheelRadius(), i = m->gearRatio();
  const double rebound_omega = std::sqrt(2 * m->drive().guidance_stiffness_n_m / m->drive().wheelset_mass_kg);
  const double coupling_omega = 2 * std::numbers::pi * m->drive().coupling_frequency_hz;
  Vector s(DriveModel::kStates);
  double v[3];
  for (int n = 0; n < 3; ++n)
    v[n] = w / (r * std::max({std::abs(m->modeAtWheel(n, 0)), std::abs(m->modeAtWheel(n, 1)), 1e-12}));
  s[DriveModel::kRotorSpeed] = i * w / r;
  s[DriveModel::kTwist] = s[DriveModel::kRotorSpeed] / coupling_omega;
  s[DriveModel::kV0] = v[0];
  s[DriveModel::kV1] = v[1];
  s[DriveModel::kV2] = v[2];
  s[DriveModel::kQ1] = v[1] / m->modeFrequency(1);
  s[DriveModel::kQ2] = v[2] / m->modeFrequency(2);
  s[DriveModel::kReboundSpeed] = w;
  s[DriveModel::kRebound] = w / rebound_omega;
  return s;
}

Vector toVector(const DriveModel::State<double>& y) { return Vector(y); }

}  // namespace wheelset::continuation
