// The drive model behind the C interface of wheelset_drive_rhs.h, for AUTO-07p's equations file
// (drive.c). Uses the drive model (drive_model.hpp, stationary_regime.hpp) and dual numbers for
// the Jacobian; nothing of the continuation library, so AUTO's branch is an independent check.

#include "wheelset_drive_rhs.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "wheelset/drive/drive_model.hpp"
#include "wheelset/drive/stationary_regime.hpp"
#include "wheelset/numerics/dual.hpp"
#include "wheelset/parameters/parameter_table.hpp"
#include "wheelset/parameters/wheelset_parameters.hpp"

namespace {

using wheelset::DriveModel;
using wheelset::DriveParameters;
using wheelset::RailCondition;
using wheelset::WheelsetParameters;
using Key = std::array<double, WHEELSET_DRIVE_PARAMETERS>;

struct Shim {
  std::mutex mutex;
  bool ready = false;
  WheelsetParameters wheelset;
  DriveParameters drive;
  std::map<Key, std::shared_ptr<const DriveModel>> cache;
  std::vector<Key> order;
};

Shim& shim() {
  static Shim s;
  return s;
}

// The model at a parameter vector: the reference set with the case's wheelset and drive, the
// parameters put in (cached: AUTO evaluates many states at one parameter vector).
std::shared_ptr<const DriveModel> modelAt(const double* par) {
  Shim& s = shim();
  const Key key{par[0], par[1], par[2], par[3], par[4]};
  std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.ready) throw std::runtime_error("wheelset_drive_setup not called");
  if (auto it = s.cache.find(key); it != s.cache.end()) return it->second;
  WheelsetParameters w = s.wheelset;
  w.modal_damping_ratio = par[2];
  DriveParameters d = s.drive;
  d.coupling_damping_degree = par[0];
  d.guidance_damping_degree = par[1];
  d.speed_m_s = par[4];
  auto m = std::make_shared<const DriveModel>(DriveModel::reference(RailCondition::kDry, par[3], &d, &w));
  s.cache.emplace(key, m);
  s.order.push_back(key);
  if (s.order.size() > 64) {
    s.cache.erase(s.order.front());
    s.order.erase(s.order.begin());
  }
  return m;
}

}  // namespace

extern "C" int wheelset_drive_setup(int undamped, double mu_s, double kappa, wheelset_drive_case* out) {
  try {
    using namespace wheelset;
    WheelsetParameters w = WheelsetParameters::fromTable(ParameterTable::reference());
    DriveParameters d = DriveParameters::fromTable(ParameterTable::reference());
    if (undamped) {
      w.modal_damping_ratio = 0.0;
      d.coupling_damping_degree = 0.0;
      d.guidance_damping_degree = 0.0;
    }
    const double mu = mu_s > 0 ? mu_s : staticFrictionForNominalAdhesionLimit(RailCondition::kDry, &w);
    const DriveModel base = DriveModel::reference(RailCondition::kDry, mu, &d, &w);
    d.speed_m_s = speedAtCreepageRatio(base, kappa);
    const DriveModel m = base.withDrive(d);
    const double q0 = m.staticLoad();
    const double s_adh = m.creep().requireAdhesionLimit(m.speed(), q0).creepage;
    const auto regimes = stationaryRegimes(m);
    if (regimes.empty()) throw std::runtime_error("no stationary regime");
    const StationaryRegime* r = &regimes.front();
    for (const auto& g : regimes)
      if (std::abs(g.creepage - kappa * s_adh) < std::abs(r->creepage - kappa * s_adh)) r = &g;
    {
      Shim& s = shim();
      std::lock_guard<std::mutex> lock(s.mutex);
      s.wheelset = w;
      s.drive = d;
      s.cache.clear();
      s.order.clear();
      s.ready = true;
    }
    out->par[0] = d.coupling_damping_degree;
    out->par[1] = d.guidance_damping_degree;
    out->par[2] = w.modal_damping_ratio;
    out->par[3] = mu;
    out->par[4] = d.speed_m_s;
    out->creepage_ratio = kappa;
    out->creepage = r->creepage;
    out->adhesion_creepage = s_adh;
    for (int k = 0; k < DriveModel::kStates; ++k) out->equilibrium[k] = r->state[k];
    // Scales of AUTO's variables (y = y_0 + scale u): the size of each state in a cycle of the
    // order of the stationary regime's own magnitudes, so that AUTO's tolerances (relative to
    // 1 + |u|) mean the same for every state. Twist: its equilibrium value; speeds: the
    // rigid-mode speed that creepage s_0 means; modal angles: that speed over the mode's
    // frequency; rebound: its equilibrium value, its speed that times the coupling frequency.
    const double twist = std::abs(r->state[DriveModel::kTwist]);
    const double omega_c = 2 * M_PI * d.coupling_frequency_hz;
    const double rigid_speed = std::abs(r->state[DriveModel::kV0]);
    const double rebound = std::abs(r->state[DriveModel::kRebound]);
    const double scale[DriveModel::kStates] = {twist,
                                               twist * omega_c,
                                               rigid_speed / m.modeFrequency(1),
                                               rigid_speed / m.modeFrequency(2),
                                               rigid_speed,
                                               rigid_speed,
                                               rigid_speed,
                                               rebound,
                                               rebound * omega_c};
    for (int k = 0; k < DriveModel::kStates; ++k) out->scale[k] = scale[k] > 0 ? scale[k] : 1.0;
    out->guidance_stiffness_n_m = d.guidance_stiffness_n_m;
    out->guidance_damping_ns_m = m.guidanceDamping();
    out->wheelset_mass_kg = d.wheelset_mass_kg;
    out->static_load_n = q0;
    out->coupling_stiffness_nm_rad = m.couplingStiffness();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wheelset_drive_setup: %s\n", e.what());
    return -1;
  }
}

namespace {
int evaluate(const double* par, const double* y, double* dy, double* dfdy);
}

extern "C" int wheelset_drive_rhs(const double* par, const double* y, double* dy, double* dfdy) {
  // Below zero damping (AUTO's steps may pass zeta = 0, where the model refuses a damping degree
  // or ratio): f is affine in zeta_a, zeta_y and zeta_t (c_a and c_y enter linearly, each
  // proportional to its degree; the elastic modes' damping terms 2 zeta_t omega_n v_n, with the
  // modes independent of the damping), so f(zeta) = f(0) + zeta / zeta_1 (f(zeta_1) - f(0))
  // extends it exactly.
  for (int k = 0; k < 3; ++k) {
    if (par[k] >= 0) continue;
    constexpr double kOne = 0.1;
    constexpr int n = WHEELSET_DRIVE_STATES;
    double p[WHEELSET_DRIVE_PARAMETERS], f0[n], f1[n], j0[n * n], j1[n * n];
    for (int i = 0; i < WHEELSET_DRIVE_PARAMETERS; ++i) p[i] = par[i];
    p[k] = 0.0;
    if (wheelset_drive_rhs(p, y, f0, dfdy ? j0 : nullptr) != 0) return -1;
    p[k] = kOne;
    if (wheelset_drive_rhs(p, y, f1, dfdy ? j1 : nullptr) != 0) return -1;
    const double t = par[k] / kOne;
    for (int i = 0; i < n; ++i) dy[i] = f0[i] + t * (f1[i] - f0[i]);
    if (dfdy)
      for (int i = 0; i < n * n; ++i) dfdy[i] = j0[i] + t * (j1[i] - j0[i]);
    return 0;
  }
  return evaluate(par, y, dy, dfdy);
}

namespace {
int evaluate(const double* par, const double* y, double* dy, double* dfdy) {
  try {
    const auto m = modelAt(par);
    const double q0 = m->staticLoad();
    if (!dfdy) {
      DriveModel::State<double> x;
      for (int k = 0; k < DriveModel::kStates; ++k) x[k] = y[k];
      const auto f = m->derivative<double>(x, q0, q0);
      for (int k = 0; k < DriveModel::kStates; ++k) dy[k] = f[k];
      return 0;
    }
    using D = wheelset::Dual<DriveModel::kStates>;
    DriveModel::State<D> x;
    for (int k = 0; k < DriveModel::kStates; ++k) x[k] = D::variable(y[k], k);
    const auto f = m->derivative<D>(x, D(q0), D(q0));
    for (int i = 0; i < DriveModel::kStates; ++i) {
      dy[i] = f[i].v;
      for (int j = 0; j < DriveModel::kStates; ++j) dfdy[i + DriveModel::kStates * j] = f[i].d[j];
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wheelset_drive_rhs: %s\n", e.what());
    return -1;
  }
}
}  // namespace

extern "C" double wheelset_drive_traction(const double* par, const double* y) {
  const auto m = modelAt(par);
  const double q0 = m->staticLoad();
  DriveModel::State<double> x;
  for (int k = 0; k < DriveModel::kStates; ++k) x[k] = y[k];
  return m->outputs<double>(x, q0, q0).traction_force_n;
}
