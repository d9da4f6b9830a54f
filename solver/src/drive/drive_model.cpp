#include "wheelset/drive/drive_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <sstream>

#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

using std::numbers::pi;

void DriveParameters::validate() const {
  requireFinite("drive.speed", speed_m_s);
  require(speed_m_s >= kMinRunningSpeed_m_s, "drive.speed", speed_m_s,
          "drive.speed >= " + formatValue(kMinRunningSpeed_m_s) +
              " m/s (the creep model describes rolling: creepage = slip velocity / V is singular at standstill)");
  requirePositive("drive.rotor_inertia", rotor_inertia_kgm2);
  requireNonNegative("drive.pinion_inertia", pinion_inertia_kgm2);
  requirePositive("drive.coupling_frequency", coupling_frequency_hz);
  if (coupling_stiffness_nm_rad) requirePositive("drive.coupling_stiffness", *coupling_stiffness_nm_rad);
  requireFinite("drive.coupling_damping_degree", coupling_damping_degree);
  require(coupling_damping_degree >= 0 && coupling_damping_degree < 1, "drive.coupling_damping_degree",
          coupling_damping_degree, "0 <= drive.coupling_damping_degree < 1");
  if (coupling_damping_nms_rad) requireNonNegative("drive.coupling_damping", *coupling_damping_nms_rad);
  requirePositive("drive.wheelset_longitudinal_mass", wheelset_mass_kg);
  requirePositive("drive.guidance_stiffness", guidance_stiffness_n_m);
  requireFinite("drive.guidance_damping_degree", guidance_damping_degree);
  require(guidance_damping_degree >= 0 && guidance_damping_degree < 1, "drive.guidance_damping_degree",
          guidance_damping_degree, "0 <= drive.guidance_damping_degree < 1");
  if (guidance_damping_ns_m) requireNonNegative("drive.guidance_damping", *guidance_damping_ns_m);
}

DriveParameters DriveParameters::fromTable(const ParameterTable& t) {
  DriveParameters d;
  d.speed_m_s = t.get("drive.nominal_speed", "m/s");
  d.rotor_inertia_kgm2 = t.get("drive.rotor_inertia", "kg*m^2");
  d.pinion_inertia_kgm2 = t.get("drive.pinion_inertia", "kg*m^2");
  d.coupling_frequency_hz = t.get("drive.coupling_frequency", "Hz");
  d.coupling_damping_degree = t.get("drive.coupling_damping_degree", "1");
  d.wheelset_mass_kg = t.get("drive.wheelset_longitudinal_mass", "kg");
  d.guidance_stiffness_n_m = t.get("drive.guidance_stiffness", "N/m");
  d.guidance_damping_degree = t.get("drive.guidance_damping_degree", "1");
  d.validate();
  return d;
}

namespace {

// Modal data of the wheelset seen by the coupling: frequencies and values at the crown.
struct CrownModes {
  std::vector<double> omega, at_crown;
};

CrownModes crownModes(const TorsionModel& torsion) {
  CrownModes c;
  for (const ChainMode& m : torsion.modes(DriveModel::kElasticModes)) {
    c.omega.push_back(m.omega_rad_s);
    c.at_crown.push_back(torsion.chain().modeState(m, torsion.parameters().crown_position_m)[0]);
  }
  return c;
}

// Rotor + coupling + modal wheelset, undamped and free: M = diag(J_m, 1, ...),
// K = k_a g g^T + diag(0, omega_n^2), g = [1, -i phi_n(b)].
std::vector<double> couplingFrequencies(const CrownModes& modes, double jm, double i, double ka) {
  const int n = 1 + static_cast<int>(modes.omega.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n), m = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g(n);
  g[0] = 1.0;
  m(0, 0) = jm;
  for (int q = 0; q + 1 < n; ++q) {
    g[1 + q] = -i * modes.at_crown[static_cast<std::size_t>(q)];
    k(1 + q, 1 + q) = modes.omega[static_cast<std::size_t>(q)] * modes.omega[static_cast<std::size_t>(q)];
  }
  k += ka * g * g.transpose();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success)
    throw ConvergenceError("eigenvalues of the rotor, coupling and wheelset (Eigen's generalised self-adjoint solver)");
  std::vector<double> f;
  const double scale = es.eigenvalues().cwiseAbs().maxCoeff();
  for (int q = 0; q < n; ++q)
    if (es.eigenvalues()[q] > 1e-10 * scale) f.push_back(std::sqrt(es.eigenvalues()[q]) / (2 * pi));
  require(!f.empty() && std::isfinite(f.front()), "drive.rotor_inertia", jm,
          "rotor + coupling + wheelset have an elastic mode (inertias and stiffness within range)");
  return f;
}

}  // namespace

std::vector<double> couplingFrequencies(const TorsionModel& torsion, double jm, double i, double ka) {
  return couplingFrequencies(crownModes(torsion), jm, i, ka);
}

double calibrateCouplingStiffness(const TorsionModel& torsion, double jm, double i, double f_hz) {
  requirePositive("drive.coupling_frequency", f_hz);
  const CrownModes modes = crownModes(torsion);
  double lo = 1e2, hi = 1e10;  // N m/rad: far below and above any traction coupling
  auto lowest = [&](double ka) { return couplingFrequencies(modes, jm, i, ka).front(); };
  require(lowest(hi) > f_hz, "drive.coupling_frequency", f_hz,
          "drive.coupling_frequency < " + formatValue(lowest(hi)) + " Hz (the rigid-coupling limit)");
  require(lowest(lo) < f_hz, "drive.coupling_frequency", f_hz,
          "drive.coupling_frequency > " + formatValue(lowest(lo)) + " Hz (the soft-coupling limit)");
  // The frequency rises monotonically with k_a: a bracketed root in ln k_a, to 1e-12 relative.
  constexpr double kLogStiffnessTol = 1e-12;
  const double x = bracketedRoot([&](double ln_ka) { return lowest(std::exp(ln_ka)) - f_hz; }, std::log(lo),
                                 std::log(hi), kLogStiffnessTol, "coupling stiffness calibration");
  return std::exp(x);
}

namespace {

PolachCreepModel makeCreep(const WheelsetParameters& w, const PolachParameters& p, const ContactParameters& c) {
  const HertzContact h = wheelRailContact(c, w.wheelRadius(), w.material, c.static_wheel_load_n);
  return PolachCreepModel(p, CreepContact::fromHertz(h, w.material, c.static_wheel_load_n));
}

double pinionAtCrown(const DriveParameters& d, const MotorParameters& m) {
  d.validate();
  m.validate();
  return m.gear_ratio * m.gear_ratio * d.pinion_inertia_kgm2;
}

}  // namespace

DriveModel::DriveModel(const WheelsetParameters& w, const DriveParameters& d, const MotorParameters& m,
                       const PolachParameters& creep, const ContactParameters& contact)
    : w_(w),
      d_(d),
      contact_(contact),
      motor_(m),
      creep_(makeCreep(w, creep, contact)),
      torsion_(w, pinionAtCrown(d, m)),
      static_load_(contact.static_wheel_load_n),
      radius_(w.wheelRadius()),
      static_terms_(creep_.loadTerms(static_load_)) {
  const double i = m.gear_ratio;
  const auto modes = torsion_.modes(kElasticModes);
  for (int n = 0; n < 3; ++n) {
    omega_[n] = modes[n].omega_rad_s;
    zeta_[n] = modes[n].rigid ? 0.0 : w_.modal_damping_ratio;
    phi_b_[n] = torsion_.chain().modeState(modes[n], w_.crown_position_m)[0];
    phi_w_[0][n] = torsion_.chain().modeState(modes[n], w_.wheel1Position())[0];
    phi_w_[1][n] = torsion_.chain().modeState(modes[n], w_.wheel2Position())[0];
  }
  k_a_ = d_.coupling_stiffness_nm_rad ? *d_.coupling_stiffness_nm_rad
                                      : calibrateCouplingStiffness(torsion_, d_.rotor_inertia_kgm2, i, d_.coupling_frequency_hz);
  coupling_omega_ = 2 * pi * couplingFrequencies(torsion_, d_.rotor_inertia_kgm2, i, k_a_).front();
  setDampingCoefficients();
}

void DriveModel::setDampingCoefficients() {
  // Damping degree of the coupling referred to the rotor-against-wheelset mode it damps:
  // zeta_a = c_a omega_c / (2 k_a), omega_c its undamped frequency (22.5 Hz when calibrated),
  // i.e. zeta = c / (2 sqrt(k J_eff)) with J_eff = k_a / omega_c^2.
  c_a_ = d_.coupling_damping_nms_rad ? *d_.coupling_damping_nms_rad
                                     : d_.coupling_damping_degree * 2.0 * k_a_ / coupling_omega_;
  c_y_ = d_.guidance_damping_ns_m ? *d_.guidance_damping_ns_m
                                  : d_.guidance_damping_degree * std::sqrt(2.0 * d_.guidance_stiffness_n_m * d_.wheelset_mass_kg);
}

DriveModel::State<double> DriveModel::derivative(const State<double>& y, const PolachCreepModel::LoadTerms& q1,
                                                 const PolachCreepModel::LoadTerms& q2, Outputs<double>* out,
                                                 double torque_factor) const {
  const double v = speed();
  return derivativeWith<double>(y, [&](int j, double s) { return creep_.force(s, v, j == 0 ? q1 : q2); }, out,
                                torque_factor);
}

DriveModel DriveModel::reference(RailCondition c, std::optional<double> mu_s, const DriveParameters* drive,
                                 const WheelsetParameters* wheelset) {
  const ParameterTable& t = ParameterTable::reference();
  PolachParameters p = PolachParameters::fromTable(t, c);
  if (mu_s) p = p.withStaticFriction(*mu_s);
  return DriveModel(wheelset ? *wheelset : WheelsetParameters::fromTable(t), drive ? *drive : DriveParameters::fromTable(t),
                    MotorParameters::fromTable(t), p, ContactParameters::fromTable(t));
}

DriveModel DriveModel::withDrive(const DriveParameters& d) const {
  // The torsion modes depend on the pinion inertia (i^2 J_p at the crown), k_a and omega_c on
  // those and on the rotor inertia and the coupling's frequency or stiffness. When none of
  // them changes (speed, damping or guidance only: the operating point's search and the
  // optimiser's inner loop), they are kept: solving them again would give the same values.
  const bool same_chain = d.pinion_inertia_kgm2 == d_.pinion_inertia_kgm2 &&
                          d.rotor_inertia_kgm2 == d_.rotor_inertia_kgm2 &&
                          d.coupling_frequency_hz == d_.coupling_frequency_hz &&
                          d.coupling_stiffness_nm_rad == d_.coupling_stiffness_nm_rad;
  if (same_chain) {
    d.validate();
    DriveModel m = *this;
    m.d_ = d;
    m.setDampingCoefficients();
    return m;
  }
  DriveModel m(w_, d, motor_.parameters(), creep_.parameters(), contact_);
  m.circuit_ = circuit_;
  return m;
}

DriveModel DriveModel::withStaticFriction(double mu_s) const {
  // Only the creep law changes: the torsion modes, k_a and the Hertz contact are kept.
  DriveModel m = *this;
  m.creep_ = PolachCreepModel(creep_.parameters().withStaticFriction(mu_s), creep_.contact());
  m.static_terms_ = m.creep_.loadTerms(m.static_load_);
  return m;
}

DriveModel DriveModel::withMotorCircuit(const EquivalentCircuitMotor& c) const {
  c.validate();
  DriveModel m = *this;
  m.circuit_ = c;
  return m;
}

double DriveModel::synchronousSpeed() const { return circuit_ ? circuit_->synchronousSpeed() : motor_.synchronousSpeed(); }

double DriveModel::motorBreakdownSlip() const {
  if (!circuit_) return motor_.breakdownSlip();
  // dC/ds = 0 of C ~ R2 s / ((R1 s + R2)^2 + X^2 s^2): s_k = R2 / sqrt(R1^2 + X^2).
  const double r1 = circuit_->stator_resistance_ohm, x = circuit_->leakage_reactance_ohm;
  return circuit_->rotor_resistance_ohm / std::sqrt(r1 * r1 + x * x);
}

double DriveModel::nominalRotorSpeed() const {
  const MotorParameters& p = motor_.parameters();
  if (!circuit_) return motor_.synchronousSpeed() * (1 - p.nominal_slip);
  // Bisection on the stable branch (slip between 0 and breakdown), where torque rises with slip.
  const double target = p.nominal_wheelset_torque_nm / p.gear_ratio, ws = synchronousSpeed();
  double lo = 0.0, hi = motorBreakdownSlip();
  require(circuit_->torque(ws * (1 - hi)) > target, "motor.circuit", circuit_->stator_resistance_ohm,
          "the equivalent circuit's breakdown torque exceeds the nominal torque");
  while (hi - lo > 1e-15) {
    const double mid = 0.5 * (lo + hi);
    (circuit_->torque(ws * (1 - mid)) < target ? lo : hi) = mid;
  }
  return ws * (1 - 0.5 * (lo + hi));
}

double DriveModel::wheelTwist(const State<double>& y) const {
  double out = 0.0;
  const double q[3] = {0.0, y[kQ1], y[kQ2]};
  for (int n = 1; n < 3; ++n) out += (phi_w_[0][n] - phi_w_[1][n]) * q[n];
  return out;
}

double DriveModel::energy(const State<double>& y) const {
  double e = 0.5 * d_.rotor_inertia_kgm2 * y[kRotorSpeed] * y[kRotorSpeed] + 0.5 * k_a_ * y[kTwist] * y[kTwist] +
             0.5 * d_.wheelset_mass_kg * y[kReboundSpeed] * y[kReboundSpeed] +
             d_.guidance_stiffness_n_m * y[kRebound] * y[kRebound];
  const double q[3] = {0.0, y[kQ1], y[kQ2]};
  for (int n = 0; n < 3; ++n) e += 0.5 * y[kV0 + n] * y[kV0 + n] + 0.5 * omega_[n] * omega_[n] * q[n] * q[n];
  return e;
}

DriveModel::PowerBalance DriveModel::power(const State<double>& y, double q1, double q2) const {
  const Outputs<double> o = outputs(y, q1, q2);
  const double i = gearRatio();
  const double twist_rate = y[kRotorSpeed] - i * (phi_b_[0] * y[kV0] + phi_b_[1] * y[kV1] + phi_b_[2] * y[kV2]);
  PowerBalance p;
  p.input_w = y[kRotorSpeed] * o.motor_torque_wheelset / i -
              speed() * (o.friction1_n * o.creepage1 + o.friction2_n * o.creepage2);
  p.dissipation_w = c_a_ * twist_rate * twist_rate + 2.0 * c_y_ * y[kReboundSpeed] * y[kReboundSpeed];
  for (int n = 0; n < 3; ++n) p.dissipation_w += 2.0 * zeta_[n] * omega_[n] * y[kV0 + n] * y[kV0 + n];
  return p;
}

std::string DriveModel::description() const {
  std::ostringstream s;
  s << "longitudinal drive: V = " << speed() << " m/s, R = " << radius_ << " m, k_a = " << k_a_
    << " N m/rad, c_a = " << c_a_ << " N m s/rad, k_y = " << d_.guidance_stiffness_n_m << " N/m, c_y = " << c_y_
    << " N s/m per box, mu_0 = " << creep_.parameters().max_friction << ", torsion modes 0/"
    << omega_[1] / (2 * pi) << "/" << omega_[2] / (2 * pi) << " Hz (i^2 J_p at the crown), motor "
    << (circuit_ ? "equivalent circuit, R1/X = " + formatValue(circuit_->stator_resistance_ohm / circuit_->leakage_reactance_ohm)
                 : std::string("Kloss"));
  return s.str();
}

}  // namespace wheelset
