#include "wheelset/drive/start_up.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "start_up_events.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/integrators.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/progress.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

void TrainParameters::validate() const {
  requirePositive("train.locomotive_mass", locomotive_mass_kg);
  requireNonNegative("train.trailing_mass", trailing_mass_kg);
  require(driven_wheelsets >= 1 && driven_wheelsets <= kMaxDrivenWheelsets, "train.driven_wheelsets", driven_wheelsets,
          "1 <= train.driven_wheelsets <= " + std::to_string(kMaxDrivenWheelsets));
  requireNonNegative("train.resistance_a", resistance_a_n);
  requireNonNegative("train.resistance_b", resistance_b_ns_m);
  requireNonNegative("train.resistance_c", resistance_c_ns2_m2);
  requireFinite("train.gradient", gradient);
  require(std::abs(gradient) <= 0.1, "train.gradient", gradient, "|train.gradient| <= 0.1 (100 per mille: any railway)");
}

TrainParameters TrainParameters::fromTable(const ParameterTable& t) {
  TrainParameters p;
  p.locomotive_mass_kg = t.get("train.locomotive_mass", "kg");
  p.trailing_mass_kg = t.get("train.trailing_mass", "kg");
  p.driven_wheelsets = t.getCount("train.driven_wheelsets", 1, TrainParameters::kMaxDrivenWheelsets);
  p.resistance_a_n = t.get("train.resistance_a", "N");
  p.resistance_b_ns_m = t.get("train.resistance_b", "N*s/m");
  p.resistance_c_ns2_m2 = t.get("train.resistance_c", "N*s^2/m^2");
  p.gradient = t.get("train.gradient", "1");
  p.validate();
  return p;
}

void StartUpOptions::validate() const {
  requireFinite("start_speed", start_speed_m_s);
  require(start_speed_m_s >= DriveParameters::kMinRunningSpeed_m_s, "start_speed", start_speed_m_s,
          "start_speed >= " + formatValue(DriveParameters::kMinRunningSpeed_m_s) +
              " m/s (the creep model describes rolling: creepage = slip velocity / V is singular at standstill)");
  requireFinite("target_speed", target_speed_m_s);
  require(target_speed_m_s > start_speed_m_s, "target_speed", target_speed_m_s, "target_speed > start_speed");
  requirePositive("max_duration", max_duration_s);
  require(max_duration_s <= kMaxDuration_s, "max_duration", max_duration_s,
          "max_duration <= " + formatValue(kMaxDuration_s) + " s");
  requirePositive("time_step", time_step_s);
  require(time_step_s <= 2.5e-4, "time_step", time_step_s, "time_step <= 2.5e-4 s (4 steps per period of 1 kHz)");
  requirePositive("output_rate", output_rate_hz);
  require(output_rate_hz <= 0.5 / time_step_s, "output_rate", output_rate_hz,
          "output_rate <= " + formatValue(0.5 / time_step_s) + " Hz (at least two steps per output sample)");
  requireFinite("wheel_spin_creepage", wheel_spin_creepage);
  require(wheel_spin_creepage > 0 && wheel_spin_creepage < 1, "wheel_spin_creepage", wheel_spin_creepage,
          "0 < wheel_spin_creepage < 1");
  requireFinite("burst_amplitude", burst_amplitude_n);
}

namespace {

// State indices.
enum : int {
  kTwist = 0, kRotor, kQ1, kQ2, kV0, kV1, kV2, kRebound, kReboundSpeed, kSpeed, kDistance, kPhase, kFiltered,
  kFactor, kMotorWork, kSlipLoss, kDampingLoss, kResistanceWork, kGradientWork, kStates
};
using State = Eigen::Matrix<double, kStates, 1>;

constexpr double kGravity_m_s2 = 9.80665;

// The loads of one record of a load period, as the creep law's terms at the RK4 stage times
// (sampled at 2 / h).
struct LoadRecord {
  std::vector<PolachCreepModel::LoadTerms> terms[2];
};

struct Instant {
  double traction, motor_torque, coupling_torque, f1, demand, s1, s2, f_1, f_2, measured_creepage;
};

class StartUpSystem {
 public:
  StartUpSystem(const DriveModel& m, const SupplyMotor& motor, const TractionCharacteristic& demand,
                const ControlParameters& control, const TorqueHarmonics& harmonics, const TrainParameters& train,
                const StartUpOptions& o)
      : m_(m), motor_(motor), demand_(demand), control_(control), harmonics_(harmonics), train_(train), o_(o) {
    for (int n = 0; n < 3; ++n) {
      omega_[n] = m.modeFrequency(n);
      phi_b_[n] = m.modeAtCrown(n);
      phi_w_[0][n] = m.modeAtWheel(n, 0);
      phi_w_[1][n] = m.modeAtWheel(n, 1);
      zeta_[n] = m.modeDamping(n);
    }
    m_t_ = train.equivalentMass() - m.drive().wheelset_mass_kg;
    require(m_t_ > 0, "train.locomotive_mass", train.locomotive_mass_kg,
            "the mass per driven wheelset exceeds the wheelset's own longitudinal mass");
    const double gamma = std::atan(train.gradient);
    g_sin_ = kGravity_m_s2 * std::sin(gamma);
  }

  State initial(double v0) const {
    State y = State::Zero();
    const double i = m_.gearRatio(), r = m_.wheelRadius();
    y[kRotor] = i * v0 / r;
    y[kV0] = (v0 / r) / phi_w_[0][0];  // the rigid mode's value is the same everywhere
    y[kSpeed] = v0;
    y[kFiltered] = y[kRotor];
    y[kFactor] = 1.0;
    return y;
  }

  /// dy/dt at time t with the wheels' load terms; the instant's outputs in `out` when given.
  State derivative(double t, const State& y, const PolachCreepModel::LoadTerms& q1, const PolachCreepModel::LoadTerms& q2,
                   Instant* out = nullptr) const {
    const double i = m_.gearRatio(), r = m_.wheelRadius(), v = y[kSpeed];
    const double crown_speed = phi_b_[0] * y[kV0] + phi_b_[1] * y[kV1] + phi_b_[2] * y[kV2];
    const double twist_rate = y[kRotor] - i * crown_speed;
    const double ka = m_.couplingStiffness(), ca = m_.couplingDamping(), cy = m_.guidanceDamping();
    const double ky = m_.drive().guidance_stiffness_n_m, mw = m_.drive().wheelset_mass_kg;
    const double ta = ka * y[kTwist] + ca * twist_rate;
    // Traction control: the demanded wheelset torque, the supply the controller sets for it.
    const double ramp = control_.torque_ramp_time_s > 0 ? std::min(1.0, t / control_.torque_ramp_time_s) : 1.0;
    const double factor = o_.anti_slip ? y[kFactor] : 1.0;
    const double demand = demand_.demand(v) * ramp * factor;
    const double f1 = motor_.controlledFrequency(demand / i, y[kFiltered]);
    const double cm = motor_.torque(y[kRotor], f1, motor_.voltage(f1)) *
                      (o_.harmonics ? harmonics_.factor(y[kPhase]) : 1.0);
    double wheel_speed[2], s[2], f[2];
    for (int j = 0; j < 2; ++j) {
      wheel_speed[j] = phi_w_[j][0] * y[kV0] + phi_w_[j][1] * y[kV1] + phi_w_[j][2] * y[kV2];
      s[j] = (r * wheel_speed[j] - (v + y[kReboundSpeed])) / v;
      f[j] = m_.creep().force(s[j], v, j == 0 ? q1 : q2);
    }
    const double traction = 2.0 * ky * y[kRebound] + 2.0 * cy * y[kReboundSpeed];
    const double resistance = train_.resistance(v) / train_.driven_wheelsets;
    State dy;
    dy[kTwist] = twist_rate;
    dy[kRotor] = (cm - ta) / m_.drive().rotor_inertia_kgm2;
    dy[kQ1] = y[kV1];
    dy[kQ2] = y[kV2];
    const double q[3] = {0.0, y[kQ1], y[kQ2]};
    double modal_damping = 0.0;
    for (int n = 0; n < 3; ++n) {
      const double damping = 2.0 * zeta_[n] * omega_[n] * y[kV0 + n];
      dy[kV0 + n] = phi_b_[n] * i * ta - r * (phi_w_[0][n] * f[0] + phi_w_[1][n] * f[1]) - damping - omega_[n] * omega_[n] * q[n];
      modal_damping += damping * y[kV0 + n];
    }
    dy[kSpeed] = (traction - resistance) / m_t_ - g_sin_;
    dy[kRebound] = y[kReboundSpeed];
    dy[kReboundSpeed] = (f[0] + f[1] - traction) / mw - g_sin_ - dy[kSpeed];
    dy[kDistance] = v;
    dy[kPhase] = 2 * pi * f1;
    const double tau = control_.speed_filter_time_constant_s;
    dy[kFiltered] = (y[kRotor] - y[kFiltered]) / tau;
    // Anti-slip: the measured creepage (rotor speed against train speed) and its rate.
    const double measured = (y[kFiltered] * r / i - v) / v;
    const double measured_rate = dy[kFiltered] * r / (i * v);
    const bool triggered = measured > control_.anti_slip_creepage || measured_rate > control_.anti_slip_creepage_rate_per_s;
    double dk = triggered ? -control_.anti_slip_reduction_rate_per_s : control_.anti_slip_recovery_rate_per_s;
    if ((dk < 0 && y[kFactor] <= control_.anti_slip_min_factor) || (dk > 0 && y[kFactor] >= 1.0)) dk = 0.0;
    dy[kFactor] = o_.anti_slip ? dk : 0.0;
    // Energy integrals.
    dy[kMotorWork] = cm * y[kRotor];
    dy[kSlipLoss] = f[0] * (r * wheel_speed[0] - v - y[kReboundSpeed]) + f[1] * (r * wheel_speed[1] - v - y[kReboundSpeed]);
    dy[kDampingLoss] = ca * twist_rate * twist_rate + 2.0 * cy * y[kReboundSpeed] * y[kReboundSpeed] + modal_damping;
    dy[kResistanceWork] = resistance * v;
    dy[kGradientWork] = (m_t_ + mw) * g_sin_ * v + mw * g_sin_ * y[kReboundSpeed];
    if (out) *out = {traction, i * cm, i * ta, f1, demand, s[0], s[1], f[0], f[1], measured};
    return dy;
  }

  /// Kinetic and elastic energy (J) of a state, in the absolute frame.
  double mechanicalEnergy(const State& y) const {
    const double mw = m_.drive().wheelset_mass_kg;
    double e = 0.5 * m_.drive().rotor_inertia_kgm2 * y[kRotor] * y[kRotor] + 0.5 * m_.couplingStiffness() * y[kTwist] * y[kTwist] +
               0.5 * m_t_ * y[kSpeed] * y[kSpeed] + 0.5 * mw * (y[kSpeed] + y[kReboundSpeed]) * (y[kSpeed] + y[kReboundSpeed]) +
               m_.drive().guidance_stiffness_n_m * y[kRebound] * y[kRebound];
    const double q[3] = {0.0, y[kQ1], y[kQ2]};
    for (int n = 0; n < 3; ++n) e += 0.5 * y[kV0 + n] * y[kV0 + n] + 0.5 * omega_[n] * omega_[n] * q[n] * q[n];
    return e;
  }

 private:
  const DriveModel& m_;
  const SupplyMotor& motor_;
  const TractionCharacteristic& demand_;
  const ControlParameters& control_;
  const TorqueHarmonics& harmonics_;
  const TrainParameters& train_;
  const StartUpOptions& o_;
  double omega_[3], zeta_[3], phi_b_[3], phi_w_[2][3];
  double m_t_ = 0, g_sin_ = 0;
};

LoadRecord loadRecord(const DriveModel& m, const LoadLinesAtSpeed& loads, double speed, const TimeGrid& grid, bool rough) {
  LoadRecord r;
  const std::size_t samples = grid.samples();
  if (!rough) {
    for (auto& t : r.terms) t.assign(samples, m.creep().loadTerms(m.staticLoad()));
    return r;
  }
  const ContactForceSeries q = contactForceSeries(loads(speed), m.staticLoad(), grid);
  for (int j = 0; j < 2; ++j) {
    const std::vector<double>& series = j == 0 ? q.wheel1_n : q.wheel2_n;
    r.terms[j].resize(samples);
    for (std::size_t k = 0; k < samples; ++k) r.terms[j][k] = m.creep().loadTerms(series[k]);
  }
  return r;
}

}  // namespace

StartUpResult startUp(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                      const ControlParameters& control, const TorqueHarmonics& harmonics, const TrainParameters& train,
                      const LoadLinesAtSpeed& loads, const StartUpOptions& o) {
  o.validate();
  demand.validate();
  control.validate();
  harmonics.validate();
  train.validate();
  // The model gives its modal data, its coupling and guidance coefficients and its creep law
  // (whose speed enters as an argument: the train's instantaneous one); its own speed is unused.
  const DriveModel& m = base;
  const StartUpSystem sys(m, motor, demand, control, harmonics, train, o);
  // The loads' record: one load period 1/df of the lines, with the step rounded down to a whole
  // number of steps per period (as the forced response does).
  double period = 1.0;
  if (o.rough_rails) {
    const VerticalSpectra first = loads(o.start_speed_m_s);
    require(first.frequency_hz.size() >= 2, "loads.lines", static_cast<double>(first.frequency_hz.size()),
            "at least two load lines");
    period = 1.0 / (first.frequency_hz[1] - first.frequency_hz[0]);
  }
  const double h = period / std::ceil(period / o.time_step_s - 1e-9);
  const long stride = std::max(1L, std::lround(1.0 / (o.output_rate_hz * h)));
  const long steps_per_record = std::lround(period / h);
  const TimeGrid grid{2.0 / h, period};
  const long max_steps = std::lround(o.max_duration_s / h);

  StartUpResult out;
  StartUpHistory& hist = out.history;
  State y = sys.initial(o.start_speed_m_s);
  LoadRecord record;
  long record_start = 0;  // step at which the current record starts
  const auto terms = [&](double t, int j) -> const PolachCreepModel::LoadTerms& {
    const long k = std::lround((t - record_start * h) * grid.sample_rate_hz);
    const std::size_t n = record.terms[j].size();
    return record.terms[j][static_cast<std::size_t>(std::clamp(k, 0L, static_cast<long>(n))) % n];
  };
  const auto f = [&](double t, const State& s) { return sys.derivative(t, s, terms(t, 0), terms(t, 1)); };
  const double e0 = sys.mechanicalEnergy(y);
  StartUpEvents events(o.burst_amplitude_n > 0 ? o.burst_amplitude_n
                                               : 0.1 * demand.nominal_wheelset_torque_nm / m.wheelRadius());
  std::string stop = "duration-limit";
  long k = 0;
  for (;; ++k) {
    const double t = k * h;
    if (k % steps_per_record == 0) {
      record = loadRecord(m, loads, y[kSpeed], grid, o.rough_rails);
      record_start = k;
    }
    if (k % stride == 0) {
      Instant z{};
      (void)sys.derivative(t, y, terms(t, 0), terms(t, 1), &z);
      const double s_adh = events.adhesionCreepage(m, y[kSpeed]);
      hist.time_s.push_back(t);
      hist.speed_m_s.push_back(y[kSpeed]);
      hist.distance_m.push_back(y[kDistance]);
      hist.supply_frequency_hz.push_back(z.f1);
      hist.demand_wheelset_torque_nm.push_back(z.demand);
      hist.torque_factor.push_back(o.anti_slip ? y[kFactor] : 1.0);
      hist.creepage1.push_back(z.s1);
      hist.creepage2.push_back(z.s2);
      hist.measured_creepage.push_back(z.measured_creepage);
      hist.adhesion_creepage.push_back(s_adh);
      hist.traction_force_n.push_back(z.traction);
      hist.motor_torque_wheelset_nm.push_back(z.motor_torque);
      hist.coupling_torque_wheelset_nm.push_back(z.coupling_torque);
      hist.friction1_n.push_back(z.f_1);
      hist.friction2_n.push_back(z.f_2);
      requireFiniteResult("start-up state", y.sum(), "RK4 with fixed step " + formatValue(h) + " s at t = " + formatValue(t) + " s");
      if (y[kSpeed] >= o.target_speed_m_s) { stop = "target-reached"; break; }
      if (0.5 * (z.s1 + z.s2) > o.wheel_spin_creepage) { stop = "wheel-spin"; break; }
      if (k >= max_steps) break;
    }
    if (k % kCancellationStride == 0) {
      checkCancelled("the start-up simulation");
      // Progress in speed gained towards the target (the duration limit may end it first).
      reportProgress(std::max(0.0, y[kSpeed] - o.start_speed_m_s), o.target_speed_m_s - o.start_speed_m_s, [&] {
        return "t = " + formatFixed(t, 1) + " s, " + formatFixed(3.6 * y[kSpeed], 1) + " of " +
               formatFixed(3.6 * o.target_speed_m_s, 1) + " km/h, f1 = " + formatFixed(hist.supply_frequency_hz.back(), 1) +
               " Hz";
      });
    }
    y = rk4Step(f, t, y, h);
  }
  const double t_end = k * h;
  reportProgress(1.0, 1.0, [&] {
    return "t = " + formatFixed(t_end, 1) + " s, " + formatFixed(3.6 * y[kSpeed], 1) + " km/h: " + stop;
  });
  events.finish(hist, o.anti_slip, stop, out.events);
  StartUpOutputs& r = out.outputs;
  r = events.outputs(hist);
  r.duration_s = t_end;
  r.target_reached = stop == "target-reached";
  r.wheel_spin = stop == "wheel-spin";
  r.time_to_target_s = r.target_reached ? t_end : std::numeric_limits<double>::quiet_NaN();
  r.distance_m = y[kDistance];
  r.final_speed_m_s = y[kSpeed];
  r.mean_acceleration_m_s2 = t_end > 0 ? (y[kSpeed] - o.start_speed_m_s) / t_end : 0.0;
  const double sinks = y[kSlipLoss] + y[kDampingLoss] + y[kResistanceWork] + y[kGradientWork];
  r.energy_balance_residual =
      y[kMotorWork] > 0 ? std::abs(y[kMotorWork] - sinks - (sys.mechanicalEnergy(y) - e0)) / y[kMotorWork] : 0.0;
  std::ostringstream d;
  d << "start-up, nonlinear: RK4 with fixed step " << h << " s, recorded at " << 1.0 / (stride * h) << " Hz; "
    << (o.rough_rails ? "rough-rail loads synthesised per " + formatValue(period) + " s record at the record's starting speed"
                      : std::string("smooth rails (static loads)"))
    << "; torque harmonics " << (o.harmonics ? "on" : "off") << ", anti-slip control " << (o.anti_slip ? "on" : "off");
  out.method = d.str();
  return out;
}

}  // namespace wheelset
