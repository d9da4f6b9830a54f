#pragma once
// Campbell diagram of the converter-fed drive (MODEL.md §5b): along the traction characteristic,
// at each running speed the controlled regime (traction_control.hpp), the natural frequencies of
// its linearisation (rotor-shaft, torsion 1, torsion 2, rebound: the damped frequencies |Im λ|/2π
// of the eigenvalues classified by drive_linear.hpp) and the converter's harmonic orders k f1
// (k = 6, 12). A crossing f_mode(V) = k f1(V) is a critical speed: there the pulsating torque
// drives a mode at resonance. Each crossing is located by bisection in V (both sides from the
// model, nothing interpolated) and carries the linearised response to that harmonic there
// (torque_response.hpp): |H(k f1)| a_k C̄ with C̄ the mean motor torque.
//
// Where the traction characteristic demands more than the adhesion limit at a speed (a wet rail),
// the regime is the one at (1 - adhesion_margin) times the adhesion-limit torque: where an anti-slip
// control holds the drive, just on the ascending branch; such points are marked adhesion-limited.

#include <array>
#include <string>
#include <vector>

#include "wheelset/drive/traction_control.hpp"

namespace wheelset {

inline constexpr int kCampbellModes = 4;
inline constexpr const char* kCampbellModeNames[kCampbellModes] = {"rotor-shaft", "torsion 1", "torsion 2", "rebound"};
inline constexpr int kHarmonicOrders = 2;
inline constexpr int kHarmonicOrder[kHarmonicOrders] = {6, 12};

struct CampbellOptions {
  double speed_min_m_s = 5.0 / 3.6;   // >= the drive's lowest running speed
  double speed_max_m_s = 120.0 / 3.6; // > speed_min
  int speeds = 200;                   // grid points, 2 .. kMaxSpeeds
  double adhesion_margin = 0.02;      // in (0, 0.5): distance below the adhesion limit where limited
  static constexpr int kMaxSpeeds = 100000;
  void validate() const;
};

/// The linearised response to one harmonic order at one operating point.
struct HarmonicResponse {
  double frequency_hz = 0;              // k f1
  double torque_amplitude_nm = 0;       // a_k C̄ at the motor shaft
  double traction_amplitude_n = 0;      // |T| of the guidance force
  double coupling_amplitude_nm = 0;     // |i T_a| at the wheelset
  double friction_amplitude_n = 0;      // max over the wheels of |F_j|
};

struct CampbellPoint {
  double speed_m_s = 0;
  double demand_wheelset_torque_nm = 0;  // the torque the regime carries (demand, or adhesion-limited)
  bool adhesion_limited = false;
  double supply_frequency_hz = 0, slip_frequency_hz = 0, supply_voltage_v = 0;
  double creepage = 0;
  std::array<double, kCampbellModes> mode_hz{};       // NaN where that mode is not oscillatory
  std::array<double, kCampbellModes> damping_ratio{};  // NaN likewise
  std::array<HarmonicResponse, kHarmonicOrders> harmonic{};
};

struct CampbellCrossing {
  int order = 6;
  std::string mode;
  double speed_m_s = 0;
  double frequency_hz = 0;         // the mode's = k f1 there
  double supply_frequency_hz = 0;
  double damping_ratio = 0;        // of the mode there
  bool adhesion_limited = false;
  HarmonicResponse response;
};

struct CampbellDiagram {
  std::vector<CampbellPoint> points;
  std::vector<CampbellCrossing> crossings;  // by speed
  /// Largest traction-force amplitude of any order over the grid and the crossings.
  double peak_traction_amplitude_n = 0;
  double peak_speed_m_s = 0;
  int peak_order = 0;
};

/// The diagram; cancellable (numerics/cancellation.hpp) between speeds.
CampbellDiagram campbellDiagram(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                                const TorqueHarmonics& harmonics, const CampbellOptions& options);

/// One point of the diagram at speed V (what the grid and the bisection evaluate).
CampbellPoint campbellPoint(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                            const TorqueHarmonics& harmonics, double speed_m_s, double adhesion_margin);

}  // namespace wheelset
