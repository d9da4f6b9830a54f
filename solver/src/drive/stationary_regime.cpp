#include "wheelset/drive/stationary_regime.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "wheelset/numerics/dual.hpp"
#include "wheelset/numerics/scalar_root.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

using D1 = Dual<1>;

constexpr double kMinCreepage = 1e-7;   // scan start: far below any traction creepage
constexpr int kScanPoints = 600;        // logarithmic scan points per decade range
constexpr double kCreepageTol = 1e-15;  // relative: a few ulp of the creepage
constexpr double kSpeedTol = 1e-13;     // relative, for the speeds of the fixed points and bisections
constexpr int kMaxFixedPointIterations = 50;  // the fixed points below contract by ~1e-2 a step

D1 variable(double x) { return D1::variable(x, 0); }

// Creep-force value and slope at creepage s.
std::pair<double, double> creep(const DriveModel& m, double s, double load) {
  const D1 f = m.creep().force(variable(s), m.speed(), D1(load));
  return {f.v, f.d[0]};
}

// All roots of g on (lo, hi): sign changes on a logarithmic scan, each refined by Illinois
// regula falsi to kCreepageTol relative (ConvergenceError otherwise).
std::vector<double> roots(const std::function<double(double)>& g, double lo, double hi) {
  std::vector<double> out;
  const double ratio = std::pow(hi / lo, 1.0 / kScanPoints);
  double a = lo, ga = g(a);
  for (int k = 1; k <= kScanPoints; ++k) {
    const double b = k == kScanPoints ? hi : lo * std::pow(ratio, k);
    const double gb = g(b);
    if ((ga > 0) != (gb > 0)) out.push_back(bracketedRoot(g, a, b, kCreepageTol * b, "stationary-regime creepage"));
    a = b;
    ga = gb;
  }
  return out;
}

// Creepage at which the motor stops driving: the rotor reaches synchronous speed.
double synchronousCreepage(const DriveModel& m) {
  return m.synchronousSpeed() * m.wheelRadius() / (m.gearRatio() * m.speed()) - 1.0;
}

double motorTorqueAtWheelset(const DriveModel& m, double s, double speed) {
  return m.gearRatio() * m.motorTorque(m.gearRatio() * speed * (1.0 + s) / m.wheelRadius());
}

}  // namespace

StationaryRegime regimeAtCreepage(const DriveModel& m, double s) {
  requireFinite("creepage", s);
  const double v = m.speed(), r = m.wheelRadius(), i = m.gearRatio(), q0 = m.staticLoad();
  const auto [f, slope] = creep(m, s, q0);
  StationaryRegime g;
  g.creepage = s;
  g.speed_m_s = v;
  g.wheel_speed_rad_s = v * (1 + s) / r;
  g.rotor_speed_rad_s = i * g.wheel_speed_rad_s;
  g.friction_force_n = f;
  g.creep_slope_n = slope;
  // |dF/ds| within round-off of zero (relative to the linear Kalker slope): the adhesion limit.
  constexpr double kAdhesionSlopeTol = 1e-8;
  g.at_adhesion_limit = std::abs(slope) <= kAdhesionSlopeTol * m.creep().kalkerSlope(q0);
  g.ascending = slope > 0 && !g.at_adhesion_limit;
  g.wheelset_torque_nm = 2 * r * f;
  g.motor_torque_nm = motorTorqueAtWheelset(m, s, v);
  g.residual_nm = g.motor_torque_nm - g.wheelset_torque_nm;
  g.efficiency = 1 - s;
  // Fixed point: uniform rotation at creepage s, the coupling carrying the torque of the
  // creep forces, the wheelset twisted statically, the guidance carrying 2F.
  DriveModel::State<double>& y = g.state;
  y.setZero();
  const double phi0 = m.modeAtCrown(0);  // the rigid mode is uniform
  y[DriveModel::kV0] = s * v / (r * phi0);
  y[DriveModel::kRotorSpeed] = i * v * s / r;
  const double ta = g.wheelset_torque_nm / i;
  y[DriveModel::kTwist] = ta / m.couplingStiffness();
  for (int n = 1; n <= 2; ++n) {
    const double w = m.modeFrequency(n);
    y[DriveModel::kQ1 + n - 1] =
        (m.modeAtCrown(n) * i * ta - r * f * (m.modeAtWheel(n, 0) + m.modeAtWheel(n, 1))) / (w * w);
  }
  y[DriveModel::kRebound] = f / m.drive().guidance_stiffness_n_m;
  return g;
}

std::vector<StationaryRegime> stationaryRegimes(const DriveModel& m) {
  const double s_sync = synchronousCreepage(m);
  requireInDomain(s_sync > kMinCreepage, "drive.speed", m.speed(),
          "the motor drives at this speed (rotor below synchronous speed at ideal rolling)");
  auto g = [&](double s) {
    return motorTorqueAtWheelset(m, s, m.speed()) - 2.0 * m.wheelRadius() * m.creep().force(s, m.speed(), m.staticLoad());
  };
  // Creepage up to synchronism, but not beyond the creep model's range.
  const double s_max = std::min(s_sync * (1 - 1e-12), PolachCreepModel::kMaxCreepage);
  std::vector<StationaryRegime> out;
  for (double s : roots(g, kMinCreepage, s_max)) out.push_back(regimeAtCreepage(m, s));
  return out;
}

std::vector<StationaryRegime> regimesAtTorque(const DriveModel& m, double torque) {
  requirePositive("wheelset_torque", torque);
  auto g = [&](double s) { return 2 * m.wheelRadius() * m.creep().force(s, m.speed(), m.staticLoad()) - torque; };
  std::vector<StationaryRegime> out;
  for (double s : roots(g, kMinCreepage, PolachCreepModel::kMaxCreepage)) {
    StationaryRegime r = regimeAtCreepage(m, s);
    r.residual_nm = r.wheelset_torque_nm - torque;
    out.push_back(r);
  }
  return out;
}

namespace {

// The operating-point searches below are nested root finds over the creep law (hundreds of
// adhesion limits, ~1 ms each search) whose inputs do not change when an optimiser varies a
// design variable they do not read (the crown position, the damping, the guidance). Each keeps
// its last answer per thread, keyed on every input it reads, compared exactly: a hit returns
// the value the search would compute, bit for bit.
using SearchKey = std::vector<double>;

void appendCreep(SearchKey& k, const PolachCreepModel& c) {
  const PolachParameters& p = c.parameters();
  const CreepContact& q = c.contact();
  k.insert(k.end(), {p.initial_slope_reduction, p.slip_slope_reduction, p.max_friction, p.friction_limit_ratio,
                     p.friction_decay_s_m, q.shear_modulus_pa, q.reference_load_n, q.semi_axis_x_m, q.semi_axis_y_m,
                     q.c11});
}

// What motorTorqueAtWheelset, synchronousSpeed, motorBreakdownSlip and nominalRotorSpeed read.
void appendMotor(SearchKey& k, const DriveModel& m) {
  const MotorParameters& p = m.motor().parameters();
  k.insert(k.end(), {p.nominal_wheelset_torque_nm, p.gear_ratio, p.breakdown_torque_ratio, p.nominal_slip,
                     p.nominal_speed_m_s, p.reference_wheel_radius_m, m.synchronousSpeed(), m.motorBreakdownSlip()});
  if (const auto& c = m.motorCircuit()) {
    k.insert(k.end(), {1.0, static_cast<double>(c->pole_pairs), c->phase_voltage_v, c->supply_frequency_hz,
                       c->stator_resistance_ohm, c->rotor_resistance_ohm, c->leakage_reactance_ohm});
  } else {
    k.push_back(0.0);
  }
}

template <class Search>
double memoised(SearchKey& last_key, double& last_value, SearchKey key, const Search& search) {
  if (!last_key.empty() && key == last_key) return last_value;
  const double v = search();  // a throw leaves the previous entry in place
  last_key = std::move(key);
  last_value = v;
  return v;
}

double searchSpeedAtCreepageRatio(const DriveModel& m, double kappa) {
  const double r = m.wheelRadius(), q0 = m.staticLoad();
  // Balance at speed V: motor torque at kappa s_adh(V) minus the creep torque there.
  auto imbalance = [&](double v) {
    const double s = kappa * m.creep().requireAdhesionLimit(v, q0).creepage;
    return motorTorqueAtWheelset(m, s, v) - 2 * r * m.creep().force(s, v, q0);
  };
  // On the motor's stable branch (slip below breakdown) the motor torque falls with speed:
  // imbalance > 0 at the breakdown end, < 0 near synchronism.
  const double v_sync = m.synchronousSpeed() * r / m.gearRatio();
  const double v_breakdown = v_sync * (1 - m.motorBreakdownSlip());
  const double s_guess = kappa * m.creep().requireAdhesionLimit(v_breakdown, q0).creepage;
  double lo = v_breakdown / (1 + s_guess), hi = v_sync;
  requireInDomain(imbalance(lo) > 0, "creepage_ratio", kappa,
          "the motor reaches this creepage below its breakdown torque (adhesion torque < i C_k)");
  return bracketedRoot(imbalance, lo, hi, kSpeedTol * hi, "speed at the creepage ratio");
}

}  // namespace

double speedAtCreepageRatio(const DriveModel& m, double kappa) {
  requirePositive("creepage_ratio", kappa);
  SearchKey key = {kappa, m.wheelRadius(), m.staticLoad()};
  appendCreep(key, m.creep());
  appendMotor(key, m);
  thread_local SearchKey last_key;
  thread_local double last_value = 0;
  return memoised(last_key, last_value, std::move(key), [&] { return searchSpeedAtCreepageRatio(m, kappa); });
}

NominalTorquePoint nominalTorqueSpeed(const DriveModel& m) {
  const MotorParameters& mp = m.motor().parameters();
  const double r = m.wheelRadius(), q0 = m.staticLoad();
  const double rotor_nominal = m.nominalRotorSpeed();
  const double v_ideal = rotor_nominal * r / m.gearRatio();  // speed at ideal rolling
  NominalTorquePoint p;
  double v = v_ideal, change = 0;
  bool converged = false;
  for (int it = 0; it < kMaxFixedPointIterations && !converged; ++it) {
    const auto adh = m.creep().requireAdhesionLimit(v, q0);
    p.adhesion_torque_nm = 2 * r * adh.force_n;
    if (p.adhesion_torque_nm < mp.nominal_wheelset_torque_nm) return NominalTorquePoint{false, v, 0, 0, p.adhesion_torque_nm};
    // Ascending-branch creepage transmitting the nominal torque (below the limit F rises).
    p.creepage = bracketedRoot(
        [&](double s) { return 2 * r * m.creep().force(s, v, q0) - mp.nominal_wheelset_torque_nm; }, 0.0,
        adh.creepage, kCreepageTol * adh.creepage, "nominal-torque creepage");
    const double v_new = v_ideal / (1 + p.creepage);
    change = std::abs(v_new - v) / v;
    converged = change <= kSpeedTol;
    v = v_new;
  }
  if (!converged)
    throw ConvergenceError("nominal-torque speed (fixed point v = v_ideal / (1 + s_0(v)))", kSpeedTol, change,
                           kMaxFixedPointIterations);
  p.achievable = true;
  p.speed_m_s = v;
  p.efficiency = 1 - p.creepage;
  return p;
}

namespace {

double searchStaticFrictionForNominalAdhesionLimit(const DriveModel& base) {
  // The adhesion torque at the nominal-torque speed grows with mu_s: a bracketed root on mu_s.
  // Only the creep model depends on mu_s, so the drive model is not rebuilt per trial.
  const double cn = base.motor().parameters().nominal_wheelset_torque_nm;
  const double v_ideal = base.nominalRotorSpeed() * base.wheelRadius() / base.gearRatio();
  const double q0 = base.staticLoad();
  auto margin = [&](double mu) {
    const PolachCreepModel creep(base.creep().parameters().withStaticFriction(mu), base.creep().contact());
    // Speed at which the rotor turns at its nominal speed with the adhesion-limit creepage of
    // that speed: the fixed point v = v_ideal / (1 + s_adh(v)), a contraction (s_adh varies
    // slowly with v).
    double v = v_ideal, change = 0;
    for (int it = 0; it < kMaxFixedPointIterations; ++it) {
      const auto adh = creep.requireAdhesionLimit(v, q0);
      const double v_new = v_ideal / (1 + adh.creepage);
      change = std::abs(v_new - v) / v;
      v = v_new;
      if (change <= kSpeedTol) return 2 * base.wheelRadius() * creep.requireAdhesionLimit(v, q0).force_n - cn;
    }
    throw ConvergenceError("adhesion-limit speed at the nominal rotor speed (v = v_ideal / (1 + s_adh(v)))", kSpeedTol,
                           change, kMaxFixedPointIterations);
  };
  constexpr double kMuLow = 0.02, kMuHigh = 1.0;  // the creep model's admissible range of mu_s
  constexpr double kMuTol = 1e-12;                // absolute, far below any physical meaning
  requireInDomain(margin(kMuHigh) > 0, "drive.nominal_wheelset_torque", cn,
                  "the nominal torque is transmissible with mu_s <= 1 (the adhesion-limit point without a static friction)");
  return bracketedRoot(margin, kMuLow, kMuHigh, kMuTol, "static friction for the nominal adhesion limit");
}

}  // namespace

double staticFrictionForNominalAdhesionLimit(const DriveModel& base) {
  SearchKey key = {base.wheelRadius(), base.staticLoad(), base.nominalRotorSpeed()};
  appendCreep(key, base.creep());
  appendMotor(key, base);
  thread_local SearchKey last_key;
  thread_local double last_value = 0;
  return memoised(last_key, last_value, std::move(key),
                  [&] { return searchStaticFrictionForNominalAdhesionLimit(base); });
}

double staticFrictionForNominalAdhesionLimit(RailCondition c, const WheelsetParameters* w) {
  return staticFrictionForNominalAdhesionLimit(DriveModel::reference(c, std::nullopt, nullptr, w));
}

}  // namespace wheelset
