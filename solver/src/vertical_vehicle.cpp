#include "wheelset/vertical_vehicle.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "wheelset/validation.hpp"

namespace wheelset {

using std::numbers::pi;

void SuspensionParameters::validate() const {
  requirePositive("bogie.mass_per_wheelset", bogie_mass_kg);
  requirePositive("bogie.roll_inertia_per_wheelset", bogie_roll_inertia_kgm2);
  requirePositive("primary.stiffness", primary_stiffness_n_m);
  requireNonNegative("primary.damping", primary_damping_ns_m);
}

SuspensionParameters SuspensionParameters::fromTable(const ParameterTable& t) {
  SuspensionParameters s;
  s.bogie_mass_kg = t.get("bogie.mass_per_wheelset", "kg");
  s.bogie_roll_inertia_kgm2 = t.get("bogie.roll_inertia_per_wheelset", "kg*m^2");
  s.primary_stiffness_n_m = t.get("primary.stiffness", "N/m");
  s.primary_damping_ns_m = t.get("primary.damping", "N*s/m");
  s.validate();
  return s;
}

VerticalVehicle::VerticalVehicle(const WheelsetParameters& w, const SuspensionParameters& s, int n_elastic, bool damped)
    : w_(w), s_(s), damped_(damped), beam_(w, /*with_axle_boxes=*/true) {
  s_.validate();
  require(n_elastic >= 0 && n_elastic <= 50, "vertical.elastic_modes", n_elastic, "0 <= vertical.elastic_modes <= 50");
  modes_ = beam_.modes(n_elastic);
  const int nm = static_cast<int>(modes_.size()), n = nm + 2;
  const double mid = 0.5 * w.axle_length_m;
  const double box_x[2] = {mid - w.axle_box_half_spacing_m, mid + w.axle_box_half_spacing_m};
  const double wheel_x[2] = {w.wheel1Position(), w.wheel2Position()};
  mass_ = Eigen::MatrixXd::Zero(n, n);
  stiffness_ = Eigen::MatrixXd::Zero(n, n);
  damping_ = Eigen::MatrixXd::Zero(n, n);
  at_wheels_ = Eigen::MatrixXd::Zero(n, 2);
  at_boxes_ = Eigen::MatrixXd::Zero(n, 2);
  bogie_above_wheels_ = Eigen::MatrixXd::Zero(n, 2);
  const double zeta = damped ? w.modal_damping_ratio : 0.0;
  for (int m = 0; m < nm; ++m) {
    const double wn = modes_[m].omega_rad_s;
    mass_(m, m) = 1.0;  // mass-normalised modes
    stiffness_(m, m) = wn * wn;
    damping_(m, m) = modes_[m].rigid ? 0.0 : 2.0 * zeta * wn;
  }
  mass_(nm, nm) = s_.bogie_mass_kg;
  mass_(nm + 1, nm + 1) = s_.bogie_roll_inertia_kgm2;
  const double c1 = damped ? s_.primary_damping_ns_m : 0.0;
  for (int j = 0; j < 2; ++j) {
    // Suspension j stretches by w(x_box) - (z_b + y_box phi_b).
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (int m = 0; m < nm; ++m) {
      g[m] = beam_.chain().modeState(modes_[m], box_x[j])[0];
      at_boxes_(m, j) = g[m];
      at_wheels_(m, j) = beam_.chain().modeState(modes_[m], wheel_x[j])[0];
    }
    g[nm] = -1.0;
    g[nm + 1] = -(box_x[j] - mid);
    stiffness_ += s_.primary_stiffness_n_m * g * g.transpose();
    damping_ += c1 * g * g.transpose();
    bogie_above_wheels_(nm, j) = 1.0;
    bogie_above_wheels_(nm + 1, j) = wheel_x[j] - mid;
  }
}

VehicleReceptance VerticalVehicle::receptance(double omega) const {
  const Eigen::MatrixXcd z = stiffness_.cast<Complex>() + Complex(0, omega) * damping_.cast<Complex>() -
                             (omega * omega) * mass_.cast<Complex>();
  const Eigen::MatrixXcd x = z.partialPivLu().solve(at_wheels_.cast<Complex>());
  VehicleReceptance r;
  r.wheels = at_wheels_.transpose().cast<Complex>() * x;
  r.axle_boxes = at_boxes_.transpose().cast<Complex>() * x;
  r.bogie_above_wheels = bogie_above_wheels_.transpose().cast<Complex>() * x;
  return r;
}

VehicleReceptance VerticalVehicle::exactReceptance(double omega) const {
  const auto& chain = beam_.chain();
  const double eta = damped_ ? 2.0 * w_.modal_damping_ratio : 0.0;
  const int nc = chain.dofCount(), n = nc + 2;
  Eigen::MatrixXcd z = Eigen::MatrixXcd::Zero(n, n);
  z.topLeftCorner(nc, nc) = chain.dynamicStiffness<Complex>(omega, Complex(1.0, eta));
  const double mid = 0.5 * w_.axle_length_m;
  const Complex k1(s_.primary_stiffness_n_m, omega * (damped_ ? s_.primary_damping_ns_m : 0.0));
  int box_dof[2];
  for (int j = 0; j < 2; ++j) {
    const double x = mid + (j == 0 ? -1.0 : 1.0) * w_.axle_box_half_spacing_m;
    box_dof[j] = chain.nodeAt(x) * ContinuumChain<BendingField>::kDof;
    Eigen::VectorXcd g = Eigen::VectorXcd::Zero(n);
    g[box_dof[j]] = 1.0;
    g[nc] = -1.0;
    g[nc + 1] = -(x - mid);
    z += k1 * g * g.transpose();
  }
  z(nc, nc) -= omega * omega * s_.bogie_mass_kg;
  z(nc + 1, nc + 1) -= omega * omega * s_.bogie_roll_inertia_kgm2;
  const int wheel_dof[2] = {chain.nodeAt(w_.wheel1Position()) * 2, chain.nodeAt(w_.wheel2Position()) * 2};
  Eigen::MatrixXcd f = Eigen::MatrixXcd::Zero(n, 2);
  f(wheel_dof[0], 0) = 1.0;
  f(wheel_dof[1], 1) = 1.0;
  const Eigen::MatrixXcd x = z.partialPivLu().solve(f);
  VehicleReceptance r;
  for (int j = 0; j < 2; ++j)
    for (int c = 0; c < 2; ++c) {
      r.wheels(j, c) = x(wheel_dof[j], c);
      r.axle_boxes(j, c) = x(box_dof[j], c);
      r.bogie_above_wheels(j, c) = x(nc, c) + ((j == 0 ? w_.wheel1Position() : w_.wheel2Position()) - mid) * x(nc + 1, c);
    }
  return r;
}

double VerticalVehicle::bogieBounceHz() const {
  return std::sqrt(2.0 * s_.primary_stiffness_n_m / s_.bogie_mass_kg) / (2 * pi);
}
double VerticalVehicle::bogieRollHz() const {
  const double arm = w_.axle_box_half_spacing_m;
  return std::sqrt(2.0 * s_.primary_stiffness_n_m * arm * arm / s_.bogie_roll_inertia_kgm2) / (2 * pi);
}
double VerticalVehicle::wheelsetMass() const {
  return w_.axleMassPerLength() * w_.axle_length_m + 2 * w_.wheelMass() + w_.crown_mass_kg + 2 * w_.axle_box_mass_kg;
}

}  // namespace wheelset
