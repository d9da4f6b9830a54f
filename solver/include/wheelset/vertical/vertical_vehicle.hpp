#pragma once
// The vehicle side of the vertical interaction (MODEL.md §4): the wheelset as the bending beam
// with five rigid bodies (two wheels, crown, two axle boxes), represented by its bounce and roll
// rigid modes and first elastic modes, carrying the bogie's suspended mass per wheelset (mass
// M_b, roll inertia J_b) on two Kelvin–Voigt primary suspensions (k_1, c_1) at the axle boxes.
//
// Coordinates: displacements positive downward; lateral position y = x - l/2 along the axle.
// The bogie has bounce z_b and roll phi_b; its point above y moves z_b + y phi_b.
// Output: receptance matrices (2 x 2, m/N) for downward forces at the two wheels.

#include <Eigen/Core>
#include <vector>

#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/numerics/complex.hpp"
#include "wheelset/parameters/parameter_table.hpp"

namespace wheelset {

/// Bogie suspended mass per wheelset and primary suspension (per axle box).
struct SuspensionParameters {
  double bogie_mass_kg = 4000.0;           // M_b > 0
  double bogie_roll_inertia_kgm2 = 2500.0; // J_b > 0
  double primary_stiffness_n_m = 1.2e6;    // k_1 > 0, each box
  double primary_damping_ns_m = 20e3;      // c_1 >= 0, each box

  void validate() const;
  static SuspensionParameters fromTable(const ParameterTable& t);
};

/// Responses of the vehicle to unit downward forces at wheel 1 and wheel 2 (columns).
struct VehicleReceptance {
  Eigen::Matrix2cd wheels;       // displacement at the wheels (contact points), m/N
  Eigen::Matrix2cd axle_boxes;   // displacement at axle box 1 (wheel-1 side) and box 2, m/N
  Eigen::Matrix2cd bogie_above_wheels;  // suspended-mass displacement above wheel 1 and 2, m/N
};

class VerticalVehicle {
 public:
  /// n_elastic elastic wheelset modes (>= 0); `damped` = false drops c_1 and the modal damping.
  VerticalVehicle(const WheelsetParameters& w, const SuspensionParameters& s, int n_elastic = 2, bool damped = true);

  /// By modal superposition of the wheelset coupled with the bogie (4 + 2 DOF by default): the
  /// modal dynamic stiffness is diagonal plus the suspension's rank 2, inverted by the Woodbury
  /// identity (or by elimination, where a modal term nears zero).
  VehicleReceptance receptance(double omega_rad_s) const;
  /// The same with its wheels block computed beforehand (wheelReceptanceLines at omega).
  VehicleReceptance receptance(double omega_rad_s, const Eigen::Matrix2cd& wheels) const;
  /// The same modal system solved by Gaussian elimination of its dynamic stiffness: the
  /// independent route that checks the Woodbury one.
  VehicleReceptance receptanceByElimination(double omega_rad_s) const;
  /// Its `wheels` block alone (the contact-force problem needs no other), the same values.
  Eigen::Matrix2cd wheelReceptance(double omega_rad_s) const;
  /// The same at n circular frequencies at once (vehicle_wheel_lines.cpp: the Woodbury sums laid
  /// out over the lines, so that they vectorise), the values of the call above line by line.
  void wheelReceptanceLines(const double* omega_rad_s, std::size_t n, Eigen::Matrix2cd* out) const;
  /// Exactly: the wheelset's dynamic stiffness (all modes, hysteretic loss factor 2 zeta_t on
  /// EI when damped) coupled with the bogie; for checking the modal truncation.
  VehicleReceptance exactReceptance(double omega_rad_s) const;

  /// Eigenfrequencies (Hz) of the bogie on the primary suspension with the wheelset held:
  /// bounce sqrt(2 k_1 / M_b)/2pi and roll sqrt(2 k_1 s^2 / J_b)/2pi (s: box half spacing).
  double bogieBounceHz() const;
  double bogieRollHz() const;
  /// Total wheelset mass (axle, wheels, crown, axle boxes), kg.
  double wheelsetMass() const;

  const BendingModel& wheelset() const { return beam_; }
  const SuspensionParameters& suspension() const { return s_; }

 private:
  WheelsetParameters w_;
  SuspensionParameters s_;
  bool damped_;
  BendingModel beam_;
  std::vector<ChainMode> modes_;
  // Modal system: q = [wheelset modal coordinates, z_b, phi_b].
  Eigen::MatrixXd mass_, stiffness_, damping_;
  Eigen::MatrixXd at_wheels_, at_boxes_, bogie_above_wheels_;  // (n_dof x 2) projections
  // The same system as diagonal + rank 2: K = diag(k) + k_1 G G^T, C = diag(c) + c_1 G G^T,
  // M = diag(m), G = [g_1 g_2] the suspension stretch per unit coordinate: the receptance by the
  // Woodbury identity (vertical_vehicle.cpp).
  Eigen::VectorXd diag_k_, diag_c_, diag_m_;
  Eigen::MatrixXd suspension_;  // G, n_dof x 2
  double k1_ = 0, c1_ = 0;
  // Row i: the products p_i q_i of every pair of projections the Woodbury sums need (the wheels'
  // pairs first), so that one pass over the coordinates forms every sum.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> pair_products_;
  void fillPairProducts();
  bool woodburyBoxesAndBogie(double omega, VehicleReceptance& r) const;
};

}  // namespace wheelset
