#pragma once
// Stationary regimes of the drive (MODEL.md §5, analysis 1): constant wheel loads Q0, constant
// creepage s_0 on both wheels, the motor torque at the wheelset balancing the torque of the
// creep forces:  i C_m(i V (1 + s_0) / R) = 2 R F(s_0, V, Q0).
// Roots are bracketed on a logarithmic scan of the creepage and refined by Newton–Raphson
// (with bisection as a safeguard), so every root is found, on both branches of the creep curve:
// ascending (dF/ds > 0, the creep forces damp the drive) and descending (dF/ds < 0).

#include <functional>
#include <vector>

#include "wheelset/drive/drive_model.hpp"

namespace wheelset {

struct StationaryRegime {
  double creepage = 0;            // s_0
  double speed_m_s = 0;           // V
  double wheel_speed_rad_s = 0;   // Omega_0 = V (1 + s_0) / R
  double rotor_speed_rad_s = 0;   // i Omega_0
  double wheelset_torque_nm = 0;  // 2 R F (= i C_m at a balanced regime)
  double motor_torque_nm = 0;     // i C_m at the wheelset, at this rotor speed
  double friction_force_n = 0;    // F per wheel
  double creep_slope_n = 0;       // dF/ds at s_0 (N per unit creepage)
  bool ascending = true;          // dF/ds > 0: stable branch of the creep curve
  bool at_adhesion_limit = false; // dF/ds = 0 within round-off
  /// "ascending", "descending" or "adhesion limit".
  const char* branch() const { return at_adhesion_limit ? "adhesion limit" : ascending ? "ascending" : "descending"; }
  double efficiency = 1;          // 1 - s_0
  double residual_nm = 0;         // i C_m - 2 R F
  DriveModel::State<double> state = DriveModel::State<double>::Zero();  // the fixed point
};

/// The fixed point of the model for creepage s_0 with the creep forces of s_0 (the motor
/// torque is whatever the rotor speed gives; residual_nm reports the imbalance).
StationaryRegime regimeAtCreepage(const DriveModel& m, double creepage);

/// All balanced regimes of the model (motor characteristic against creep forces) at its speed,
/// for creepages in (0, s_sync) where the motor drives.
std::vector<StationaryRegime> stationaryRegimes(const DriveModel& m);

/// The creepages at which the creep forces transmit a prescribed wheelset torque C (N m):
/// two roots (ascending, descending) below the adhesion limit, none above it.
std::vector<StationaryRegime> regimesAtTorque(const DriveModel& m, double wheelset_torque_nm);

/// The running speed at which the motor's stationary regime sits at creepage ratio kappa times
/// the adhesion-limit creepage (kappa = 1: at the adhesion limit; kappa > 1: on the descending
/// branch), by bisection on V; motor supply fixed.
double speedAtCreepageRatio(const DriveModel& m, double kappa = 1.0);

/// The running speed at which the motor develops its nominal torque (rotor at its nominal
/// speed): V = V_n (R / R_ref) / (1 + s_0) with 2 R F(s_0, V) = C_n on the ascending branch.
struct NominalTorquePoint {
  bool achievable = false;  // false: the adhesion limit is below the nominal torque
  double speed_m_s = 0;
  double creepage = 0;
  double efficiency = 0;     // 1 - s_0
  double adhesion_torque_nm = 0;  // 2 R F_max at that speed
};
NominalTorquePoint nominalTorqueSpeed(const DriveModel& m);

/// Static friction mu_s (mu_0) for which the adhesion limit of the model transmits exactly the
/// nominal torque at the speed where the motor develops it: the drive then works at the
/// adhesion limit at its nominal point (the reference case of the forced response).
double staticFrictionForNominalAdhesionLimit(const DriveModel& m);
/// The same for the reference set (new wheels unless w is given) and a rail condition.
double staticFrictionForNominalAdhesionLimit(RailCondition c, const WheelsetParameters* w = nullptr);

}  // namespace wheelset
