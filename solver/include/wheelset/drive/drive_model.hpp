#pragma once
// Longitudinal drive model of the driving wheelset (MODEL.md §5), time domain, nonlinear.
//
// Chain: rotor (J_m) – elastic shaft + coupling (k_a, c_a) – pinion (J_p) – rigid gear (ratio i)
// – crown – wheelset torsion (rigid + 2 elastic modes of §1, with i^2 J_p put into the crown
// inertia of the modal basis) – creep forces at the wheels (radius R) – rebound x of the
// wheelset on two Kelvin–Voigt guidance elements (k_y, c_y each) to the bogie frame, which moves
// at constant speed V.
//
// Frame: angles and speeds are perturbations about ideal rolling, Omega_ref = V / R (rotor
// i Omega_ref); a stationary regime with creepage s_0 is then a fixed point with a constant
// rigid-mode velocity. State (9): y = [u, w_m, q1, q2, v0, v1, v2, x, x_dot] with
//   u   = phi_m - i theta_b   twist of shaft + coupling (rad, motor side), theta_b = theta(b)
//   w_m = phi_m'              rotor speed perturbation (rad/s)
//   q_n, v_n = q_n'           modal coordinates and velocities (n = 0 rigid: its angle does not
//                             enter the physics and is not a state)
//   x, x_dot                  rebound, wheelset ahead of the frame (m, m/s)
// Equations:
//   T_a = k_a u + c_a u',  u' = w_m - i sum_n Phi_n(b) v_n
//   J_m w_m' = C_m(i Omega_ref + w_m) - T_a
//   v_n' = Phi_n(b) i T_a - R sum_j Phi_n(x_j) F_j - 2 zeta_n omega_n v_n - omega_n^2 q_n
//   m_w x'' = F_1 + F_2 - 2 c_y x' - 2 k_y x,     traction force to the bogie T = 2 k_y x + 2 c_y x'
//   s_j = (R theta'(x_j) - x') / V,   F_j = F_Polach(s_j, V, Q_j(t))
// Damping degrees (properties of the elements, referred to the motion each one governs):
// zeta_a = c_a / (2 sqrt(k_a J_eff)) with J_eff = k_a / omega_c^2, omega_c the undamped
// rotor-against-wheelset frequency (so zeta_a is that mode's damping ratio when nothing else
// damps it); zeta_y = 2 c_y / (2 sqrt(2 k_y m_w)) for the two guidance elements in parallel.
// Two torque outputs, both referred to the wheelset: the motor torque is the electromagnetic
// torque i C_m, the coupling torque the torque the shaft + coupling transmits, i T_a (the thesis's
// "motor torque" may be either; they differ by the rotor's inertia torque i J_m w_m').
// k_a: calibrated (unless given) so that the undamped rotor-against-wheelset frequency (motor
// slope, creep slope and all damping zero) is `coupling_frequency_hz`.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <type_traits>

#include "wheelset/contact/creep_force.hpp"
#include "wheelset/drive/motor.hpp"
#include "wheelset/wheelset/torsion_model.hpp"

namespace wheelset {

struct DriveParameters {
  double speed_m_s = 19.8333333333333;          // V >= kMinRunningSpeed_m_s, running speed
  /// Lowest running speed the drive accepts (3.6 km/h): Polach's law is a law of rolling
  /// contact, its creepage w/V is singular at standstill, and start-up is not modelled.
  static constexpr double kMinRunningSpeed_m_s = 1.0;
  double rotor_inertia_kgm2 = 12.0;             // J_m > 0
  double pinion_inertia_kgm2 = 0.5;             // J_p >= 0
  double coupling_frequency_hz = 22.5;          // > 0, calibrates k_a when k_a is not given
  std::optional<double> coupling_stiffness_nm_rad;  // k_a > 0, overrides the calibration
  double coupling_damping_degree = 0.1;         // zeta_a in [0, 1)
  std::optional<double> coupling_damping_nms_rad;   // c_a >= 0, overrides zeta_a
  double wheelset_mass_kg = 2570.0;             // m_w > 0, longitudinal
  double guidance_stiffness_n_m = 20e6;         // k_y > 0 per axle box
  double guidance_damping_degree = 0.1;         // zeta_y in [0, 1)
  std::optional<double> guidance_damping_ns_m;  // c_y >= 0 per box, overrides zeta_y

  void validate() const;
  /// Reads drive.*; the speed is the nominal V_n.
  static DriveParameters fromTable(const ParameterTable& t);
};

class DriveModel {
 public:
  static constexpr int kStates = 9;
  static constexpr int kElasticModes = 2;
  template <class T> using State = Eigen::Matrix<T, kStates, 1>;
  enum Index { kTwist = 0, kRotorSpeed, kQ1, kQ2, kV0, kV1, kV2, kRebound, kReboundSpeed };

  DriveModel(const WheelsetParameters& w, const DriveParameters& d, const MotorParameters& m,
             const PolachParameters& creep, const ContactParameters& contact);
  /// The reference set: new wheels, given rail condition and static friction mu_s (mu_0 = mu_s).
  static DriveModel reference(RailCondition c, std::optional<double> mu_s = std::nullopt,
                              const DriveParameters* drive = nullptr, const WheelsetParameters* wheelset = nullptr);

  /// The same model with other drive parameters (speed, damping, guidance): k_a is recalibrated
  /// unless given, and only when an input of the calibration changed.
  DriveModel withDrive(const DriveParameters& d) const;
  /// The same model with static friction mu_s (Polach's mu_0 = mu_s).
  DriveModel withStaticFriction(double mu_s) const;
  /// The same model with the motor's equivalent circuit instead of the Kloss characteristic.
  DriveModel withMotorCircuit(const EquivalentCircuitMotor& c) const;

  /// Motor torque at the motor shaft (N m) at rotor speed Omega: Kloss, or the equivalent circuit.
  template <class T>
  T motorTorque(const T& rotor_speed) const {
    return circuit_ ? circuit_->torque(rotor_speed) : motor_.torque(rotor_speed);
  }
  double synchronousSpeed() const;    // rad/s at the motor shaft
  double motorBreakdownSlip() const;  // slip of the motoring torque maximum
  /// Rotor speed (rad/s) at which the motor develops the nominal torque, on its stable branch.
  double nominalRotorSpeed() const;
  bool usesEquivalentCircuit() const { return circuit_.has_value(); }
  const std::optional<EquivalentCircuitMotor>& motorCircuit() const { return circuit_; }

  /// Time derivative for wheel loads Q1, Q2 (N).
  template <class T>
  State<T> derivative(const State<T>& y, const T& q1, const T& q2) const;

  /// Instantaneous outputs of the drive.
  template <class T>
  struct Outputs {
    T traction_force_n;       // T = 2 k_y x + 2 c_y x'
    T motor_torque_wheelset;  // i C_m, N m at the wheelset
    T coupling_torque_wheelset;  // i T_a = i (k_a u + c_a u'), N m at the wheelset
    T friction1_n, friction2_n;
    T creepage1, creepage2;
  };
  template <class T>
  Outputs<T> outputs(const State<T>& y, const T& q1, const T& q2) const;

  /// The time-domain forced response's right-hand side: the wheel loads given by their creep
  /// terms (precomputed per load sample), and, when `out` is given, the outputs at y from the
  /// same evaluation (a step's end outputs are the next step's first stage). The same equations
  /// as derivative<double> (derivativeWith below), equal to round-off. `torque_factor` multiplies
  /// the motor's torque C_m(Omega) (the converter's torque harmonics, drive_forced_response.hpp):
  /// in the rotor's equation and in the motor-torque output; 1 leaves every value as it is.
  State<double> derivative(const State<double>& y, const PolachCreepModel::LoadTerms& q1,
                           const PolachCreepModel::LoadTerms& q2, Outputs<double>* out = nullptr,
                           double torque_factor = 1.0) const;

  /// The right-hand side at constant wheel loads given by their creep terms, in any scalar (dual
  /// numbers: the exact Jacobian of the fixed-load drive, without a Q^(2/3) per evaluation).
  /// At constant loads a creep force depends on its creepage alone: in dual numbers it is
  /// evaluated with one derivative direction and chained, F(s) with dF/ds ds/dy (the same value,
  /// the same derivative to round-off; the Polach force in N directions cost more than the
  /// rest of the equations).
  template <class T>
  State<T> derivativeAtLoads(const State<T>& y, const PolachCreepModel::LoadTerms& q1,
                             const PolachCreepModel::LoadTerms& q2) const {
    const double v = speed();
    if constexpr (std::is_same_v<T, double>) {
      return derivativeWith<T>(y, [&](int j, const T& s) { return creep_.force(s, v, j == 0 ? q1 : q2); }, nullptr);
    } else {
      return derivativeWith<T>(
          y,
          [&](int j, const T& s) {
            const Dual<1> f = creep_.force(Dual<1>::variable(s.v, 0), v, j == 0 ? q1 : q2);
            return T(f.v, s.d * f.d[0]);
          },
          nullptr);
    }
  }

  // Model data.
  const WheelsetParameters& wheelset() const { return w_; }
  const DriveParameters& drive() const { return d_; }
  const KlossMotor& motor() const { return motor_; }
  const PolachCreepModel& creep() const { return creep_; }
  const TorsionModel& torsion() const { return torsion_; }
  double staticLoad() const { return static_load_; }
  /// The creep law's terms at the static wheel load Q0 (for derivativeAtLoads).
  const PolachCreepModel::LoadTerms& staticLoadTerms() const { return static_terms_; }
  double speed() const { return d_.speed_m_s; }
  double wheelRadius() const { return radius_; }
  double gearRatio() const { return motor_.parameters().gear_ratio; }
  double couplingStiffness() const { return k_a_; }
  double couplingDamping() const { return c_a_; }
  double guidanceDamping() const { return c_y_; }
  /// Torsion modal data: omega_n (rad/s), zeta_n, mode values at the crown and the wheels.
  double modeFrequency(int n) const { return omega_[n]; }
  double modeDamping(int n) const { return zeta_[n]; }
  double modeAtCrown(int n) const { return phi_b_[n]; }
  double modeAtWheel(int n, int wheel) const { return phi_w_[wheel][n]; }
  /// Wheel-1 minus wheel-2 rotation (rad) of a state: the twist of the axle between the wheels.
  double wheelTwist(const State<double>& y) const;
  /// Mechanical energy of the perturbation state, J:
  /// E = J_m w_m^2/2 + sum v_n^2/2 + sum omega_n^2 q_n^2/2 + k_a u^2/2 + m_w x'^2/2 + k_y x^2.
  double energy(const State<double>& y) const;
  /// dE/dt = input - dissipation, with input = w_m C_m - V sum_j F_j s_j (motor and creep
  /// forces in the perturbation frame) and dissipation = c_a u'^2 + sum 2 zeta_n omega_n v_n^2
  /// + 2 c_y x'^2 (W).
  struct PowerBalance {
    double input_w = 0;
    double dissipation_w = 0;
  };
  PowerBalance power(const State<double>& y, double q1, double q2) const;
  std::string description() const;

 private:
  WheelsetParameters w_;
  DriveParameters d_;
  ContactParameters contact_;
  KlossMotor motor_;
  std::optional<EquivalentCircuitMotor> circuit_;
  PolachCreepModel creep_;
  TorsionModel torsion_;
  double static_load_, radius_;
  PolachCreepModel::LoadTerms static_terms_;
  double k_a_, c_a_, c_y_;
  double coupling_omega_;  // undamped rotor-against-wheelset frequency omega_c, rad/s
  double omega_[3], zeta_[3], phi_b_[3], phi_w_[2][3];

  /// c_a and c_y from the damping degrees (or the given coefficients) of d_.
  void setDampingCoefficients();
  /// The equations once, for every route: creep(j, s_j) is the creep force of wheel j at
  /// creepage s_j; the outputs at y are written to `out` when it is given; the motor torque is
  /// C_m(Omega) torque_factor (1: the motor's characteristic, exactly).
  template <class T, class Creep>
  State<T> derivativeWith(const State<T>& y, const Creep& creep, Outputs<T>* out, double torque_factor = 1.0) const;
};

/// Coupling stiffness k_a (N m/rad) for which the undamped rotor-against-wheelset frequency is
/// f_hz (bisection on the eigenvalues of the free rotor + coupling + modal wheelset).
double calibrateCouplingStiffness(const TorsionModel& torsion, double rotor_inertia, double gear_ratio, double f_hz);
/// The undamped natural frequencies (Hz) of rotor + coupling + modal wheelset, zero excluded.
std::vector<double> couplingFrequencies(const TorsionModel& torsion, double rotor_inertia, double gear_ratio,
                                        double coupling_stiffness);

// ---- template definitions -------------------------------------------------------------

template <class T, class Creep>
DriveModel::State<T> DriveModel::derivativeWith(const State<T>& y, const Creep& creep, Outputs<T>* out,
                                                double torque_factor) const {
  const double i = gearRatio(), v = speed(), r = radius_;
  const T crown_speed = phi_b_[0] * y[kV0] + phi_b_[1] * y[kV1] + phi_b_[2] * y[kV2];
  const T twist_rate = y[kRotorSpeed] - i * crown_speed;
  const T ta = k_a_ * y[kTwist] + c_a_ * twist_rate;
  const T cm = motorTorque(T(i * v / r + y[kRotorSpeed])) * torque_factor;
  T wheel_speed[2];
  T s[2];
  T f[2];
  for (int j = 0; j < 2; ++j) {
    wheel_speed[j] = phi_w_[j][0] * y[kV0] + phi_w_[j][1] * y[kV1] + phi_w_[j][2] * y[kV2];
    s[j] = (r * wheel_speed[j] - y[kReboundSpeed]) / v;
    f[j] = creep(j, s[j]);
  }
  State<T> dy;
  dy[kTwist] = twist_rate;
  dy[kRotorSpeed] = (cm - ta) / d_.rotor_inertia_kgm2;
  dy[kQ1] = y[kV1];
  dy[kQ2] = y[kV2];
  const T q[3] = {T(0.0), y[kQ1], y[kQ2]};
  for (int n = 0; n < 3; ++n)
    dy[kV0 + n] = phi_b_[n] * i * ta - r * (phi_w_[0][n] * f[0] + phi_w_[1][n] * f[1]) -
                  2.0 * zeta_[n] * omega_[n] * y[kV0 + n] - omega_[n] * omega_[n] * q[n];
  dy[kRebound] = y[kReboundSpeed];
  dy[kReboundSpeed] =
      (f[0] + f[1] - 2.0 * c_y_ * y[kReboundSpeed] - 2.0 * d_.guidance_stiffness_n_m * y[kRebound]) / d_.wheelset_mass_kg;
  if (out) {
    out->traction_force_n = 2.0 * d_.guidance_stiffness_n_m * y[kRebound] + 2.0 * c_y_ * y[kReboundSpeed];
    out->motor_torque_wheelset = i * cm;
    out->coupling_torque_wheelset = i * ta;
    out->creepage1 = s[0];
    out->creepage2 = s[1];
    out->friction1_n = f[0];
    out->friction2_n = f[1];
  }
  return dy;
}

template <class T>
DriveModel::State<T> DriveModel::derivative(const State<T>& y, const T& q1, const T& q2) const {
  const double v = speed();
  return derivativeWith<T>(y, [&](int j, const T& s) { return creep_.force(s, v, j == 0 ? q1 : q2); }, nullptr);
}

template <class T>
DriveModel::Outputs<T> DriveModel::outputs(const State<T>& y, const T& q1, const T& q2) const {
  const double i = gearRatio(), v = speed(), r = radius_;
  Outputs<T> o;
  o.traction_force_n = 2.0 * d_.guidance_stiffness_n_m * y[kRebound] + 2.0 * c_y_ * y[kReboundSpeed];
  o.motor_torque_wheelset = i * motorTorque(T(i * v / r + y[kRotorSpeed]));
  const T crown_speed = phi_b_[0] * y[kV0] + phi_b_[1] * y[kV1] + phi_b_[2] * y[kV2];
  o.coupling_torque_wheelset = i * (k_a_ * y[kTwist] + c_a_ * (y[kRotorSpeed] - i * crown_speed));
  T s[2];
  for (int j = 0; j < 2; ++j)
    s[j] = (r * (phi_w_[j][0] * y[kV0] + phi_w_[j][1] * y[kV1] + phi_w_[j][2] * y[kV2]) - y[kReboundSpeed]) / v;
  o.creepage1 = s[0];
  o.creepage2 = s[1];
  o.friction1_n = creep_.force(s[0], v, q1);
  o.friction2_n = creep_.force(s[1], v, q2);
  return o;
}

}  // namespace wheelset
