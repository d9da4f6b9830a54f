#include "wheelset/stationary_regime.hpp"

#include <cmath>

#include "wheelset/dual.hpp"

#include "wheelset/validation.hpp"

namespace wheelset {

namespace {

using D1 = Dual<1>;

constexpr double kMinCreepage = 1e-7;   // scan start: far below any traction creepage
constexpr int kScanPoints = 600;        // logarithmic scan points per decade range
constexpr double kCreepageTol = 1e-14;  // Newton stops at this step in creepage

D1 variable(double x) { return D1::variable(x, 0); }

// Creep-force value and slope at creepage s.
std::pair<double, double> creep(const DriveModel& m, double s, double load) {
  const D1 f = m.creep().force(variable(s), m.speed(), D1(load));
  return {f.v, f.d[0]};
}

// All roots of g on (lo, hi), g given with its derivative.
std::vector<double> roots(const std::function<std::pair<double, double>(double)>& g, double lo, double hi) {
  std::vector<double> out;
  const double ratio = std::pow(hi / lo, 1.0 / kScanPoints);
  double a = lo, ga = g(a).first;
  for (int k = 1; k <= kScanPoints; ++k) {
    const double b = k == kScanPoints ? hi : lo * std::pow(ratio, k);
    const double gb = g(b).first;
    if ((ga > 0) != (gb > 0)) {
      double l = a, h = b, x = 0.5 * (a + b);
      const bool increasing = gb > ga;
      for (int it = 0; it < 200; ++it) {
        const auto [v, d] = g(x);
        if ((v > 0) == increasing) h = x;
        else l = x;
        double next = x - v / d;
        if (!(next > l && next < h)) next = 0.5 * (l + h);  // safeguard
        if (std::abs(next - x) < kCreepageTol * std::max(1.0, x) || h - l < kCreepageTol) {
          x = next;
          break;
        }
        x = next;
      }
      out.push_back(x);
    }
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
  require(s_sync > kMinCreepage, "drive.speed", m.speed(),
          "the motor drives at this speed (rotor below synchronous speed at ideal rolling)");
  auto g = [&](double s) {
    const D1 cm = m.gearRatio() * m.motorTorque(D1(m.gearRatio() * m.speed() / m.wheelRadius()) * (1.0 + variable(s)));
    const D1 f = m.creep().force(variable(s), m.speed(), D1(m.staticLoad()));
    const D1 r = cm - 2.0 * m.wheelRadius() * f;
    return std::pair{r.v, r.d[0]};
  };
  // Creepage up to synchronism, but not beyond the creep model's range.
  const double s_max = std::min(s_sync * (1 - 1e-12), PolachCreepModel::kMaxCreepage);
  std::vector<StationaryRegime> out;
  for (double s : roots(g, kMinCreepage, s_max)) out.push_back(regimeAtCreepage(m, s));
  return out;
}

std::vector<StationaryRegime> regimesAtTorque(const DriveModel& m, double torque) {
  requirePositive("wheelset_torque", torque);
  auto g = [&](double s) {
    const auto [f, d] = creep(m, s, m.staticLoad());
    return std::pair{2 * m.wheelRadius() * f - torque, 2 * m.wheelRadius() * d};
  };
  std::vector<StationaryRegime> out;
  for (double s : roots(g, kMinCreepage, PolachCreepModel::kMaxCreepage)) {
    StationaryRegime r = regimeAtCreepage(m, s);
    r.residual_nm = r.wheelset_torque_nm - torque;
    out.push_back(r);
  }
  return out;
}

double speedAtCreepageRatio(const DriveModel& m, double kappa) {
  requirePositive("creepage_ratio", kappa);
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
  require(imbalance(lo) > 0, "creepage_ratio", kappa,
          "the motor reaches this creepage below its breakdown torque (adhesion torque < i C_k)");
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (imbalance(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

NominalTorquePoint nominalTorqueSpeed(const DriveModel& m) {
  const MotorParameters& mp = m.motor().parameters();
  const double r = m.wheelRadius(), q0 = m.staticLoad();
  const double rotor_nominal = m.nominalRotorSpeed();
  const double v_ideal = rotor_nominal * r / m.gearRatio();  // speed at ideal rolling
  NominalTorquePoint p;
  double v = v_ideal;
  bool converged = false;
  for (int it = 0; it < 100 && !converged; ++it) {
    const auto adh = m.creep().requireAdhesionLimit(v, q0);
    p.adhesion_torque_nm = 2 * r * adh.force_n;
    if (p.adhesion_torque_nm < mp.nominal_wheelset_torque_nm) return NominalTorquePoint{false, v, 0, 0, p.adhesion_torque_nm};
    // Ascending-branch creepage transmitting the nominal torque (bisection below the limit).
    double lo = 0, hi = adh.creepage;
    while (hi - lo > 1e-15) {
      const double mid = 0.5 * (lo + hi);
      (2 * r * m.creep().force(mid, v, q0) < mp.nominal_wheelset_torque_nm ? lo : hi) = mid;
    }
    p.creepage = 0.5 * (lo + hi);
    const double v_new = v_ideal / (1 + p.creepage);
    converged = std::abs(v_new - v) < 1e-12 * v;
    v = v_new;
  }
  require(converged, "mu_s", m.creep().parameters().max_friction,
          "the nominal-torque speed converges (fixed point v = v_ideal / (1 + s_0(v)))");
  p.achievable = true;
  p.speed_m_s = v;
  p.efficiency = 1 - p.creepage;
  return p;
}

double staticFrictionForNominalAdhesionLimit(const DriveModel& base) {
  // Adhesion torque at the nominal-torque speed grows with mu_s: bisection on mu_s.
  const double cn = base.motor().parameters().nominal_wheelset_torque_nm;
  const double v_ideal = base.nominalRotorSpeed() * base.wheelRadius() / base.gearRatio();
  auto margin = [&](double mu) {
    const DriveModel m = base.withStaticFriction(mu);
    // Speed at which the rotor turns at its nominal speed with the adhesion-limit creepage
    // of that speed: fixed point v = v_ideal / (1 + s_adh(v)).
    double v = v_ideal;
    for (int it = 0; it < 100; ++it) {
      const double v_new = v_ideal / (1 + m.creep().requireAdhesionLimit(v, m.staticLoad()).creepage);
      const bool done = std::abs(v_new - v) < 1e-13 * v;
      v = v_new;
      if (done) break;
    }
    return 2 * m.wheelRadius() * m.creep().requireAdhesionLimit(v, m.staticLoad()).force_n - cn;
  };
  double lo = 0.02, hi = 1.0;
  require(margin(hi) > 0, "nominal torque", cn, "the nominal torque is transmissible with mu_s <= 1");
  while (hi - lo > 1e-10) {
    const double mid = 0.5 * (lo + hi);
    (margin(mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double staticFrictionForNominalAdhesionLimit(RailCondition c, const WheelsetParameters* w) {
  return staticFrictionForNominalAdhesionLimit(DriveModel::reference(c, std::nullopt, nullptr, w));
}

}  // namespace wheelset
