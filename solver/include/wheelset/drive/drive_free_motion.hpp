#pragma once
// Nonlinear free motion of the drive (MODEL.md §5, analyses 3 and 4): integration from a
// perturbed stationary regime with constant wheel loads, limit-cycle detection, the energy
// balance of a trajectory, and Hopf diagrams (limit-cycle amplitude against a damping degree).

#include <string>
#include <string_view>
#include <vector>

#include "wheelset/drive/drive_linear.hpp"
#include "wheelset/numerics/integrators.hpp"

namespace wheelset {

struct FreeMotionOptions {
  double duration_s = 20.0;         // > 0: long enough for a slow (0.5 1/s) growth to saturate
  /// Initial state: the stationary rebound and static modal twists scaled by 1 + perturbation
  /// (1 % by default), so that both the rebound and the torsion modes are disturbed.
  double perturbation = 0.01;
  double output_rate_hz = 4000.0;   // dense-output sampling for the analysis, > 0
  AdaptiveOptions integrator;       // Dormand–Prince 5(4)
};

/// Limit cycle found at the end of a free motion.
struct LimitCycle {
  bool exists = false;             // a steady oscillation (amplitude stable over the last windows)
  std::string state;               // "decays", "limit cycle", "grows"
  std::string mode;                // "rebound" or "torsion" (by frequency nearest the linear modes)
  double frequency_hz = 0;
  double rebound_amplitude_m = 0;  // half peak-to-peak of x - x_0 in the last window
  double twist_amplitude_rad = 0;  // half peak-to-peak of the wheel-to-wheel twist
  double traction_amplitude_n = 0; // half peak-to-peak of the traction force
  double growth_rate_per_s = 0;    // of the dominant amplitude over the last third of the record
};

struct FreeMotionResult {
  std::string integrator;  // method and tolerances
  std::vector<double> time_s, rebound_m, twist_rad, traction_n;  // dense output (deviations from x_0, ...)
  LimitCycle cycle;
  AdaptiveStats stats;
  DriveModel::State<double> final_state;
};
FreeMotionResult freeMotion(const DriveModel& m, const StationaryRegime& r, const FreeMotionOptions& o = {});

/// Energy bookkeeping of a fixed-step RK4 trajectory from y0 over `duration` (wheel loads Q0):
/// E(end) - E(start) and the time integrals of input and dissipation (Simpson's rule on the
/// RK4 steps). For any interval, delta_energy = input - dissipated.
struct EnergyBalance {
  double energy_start_j = 0, energy_end_j = 0, input_j = 0, dissipated_j = 0;
  DriveModel::State<double> end_state;
};
EnergyBalance energyBalance(const DriveModel& m, const DriveModel::State<double>& y0, double duration_s,
                            double time_step_s);

/// One point of a Hopf diagram.
struct HopfPoint {
  double damping_degree = 0;
  double max_real_part = 0;  // of the linearised regime, 1/s
  double critical_frequency_hz = 0;  // of that eigenvalue (0: real)
  LimitCycle cycle;
};
enum class HopfParameter { kCoupling, kGuidance };
/// Sweeps the damping degree of the coupling or the guidance over `degrees` at the stationary
/// regime with creepage kappa s_adh on the descending branch (the speed adjusted so the motor
/// balances it, speedAtCreepageRatio). The Hopf point is where max_real_part changes sign.
struct HopfDiagram {
  HopfParameter parameter;
  double creepage_ratio = 0;
  double speed_m_s = 0;
  std::vector<HopfPoint> points;
  double hopf_point = -1;  // interpolated damping degree of the sign change; -1 if none in range
  /// "Hopf" when a complex pair crosses (an oscillation is born), "fold" when a real
  /// eigenvalue does, "mode switch" when the leading eigenvalue changes between the two grid
  /// points (refine the grid), "" without a crossing.
  std::string crossing;
};
HopfDiagram hopfDiagram(const DriveModel& base, HopfParameter p, const std::vector<double>& degrees,
                        double creepage_ratio, const FreeMotionOptions& o = {});

/// The pieces of the diagram, so that the points can be evaluated independently (in parallel,
/// optimiser/hopf_study.hpp): the diagram's speed, one point, and the crossing of a swept grid.
double hopfSpeed(const DriveModel& base, double creepage_ratio);
HopfPoint hopfPoint(const DriveModel& base, HopfParameter p, double degree, double creepage_ratio, double speed_m_s,
                    const FreeMotionOptions& o = {});
/// Sets hopf_point and crossing from d.points (increasing degrees).
void locateHopfCrossing(HopfDiagram& d);
/// ValidationError naming `field` (or its element) unless the degrees are non-empty, strictly
/// increasing and damping degrees (0 <= z < 1).
void requireHopfDegrees(const std::vector<double>& degrees, std::string_view field = "hopf.degrees");

}  // namespace wheelset
