#pragma once
// Published figures of the thesis for the LEMA driving wheelset (MODEL.md §6): regression and
// calibration targets. The parameters behind them are not published; tests record our
// deviation from these, and tune nothing to them except where lema_reference.csv says "fit".

namespace wheelset::published {

inline constexpr double kTorsionFirstHz = 54.5;           // new wheels
inline constexpr double kTorsionSecondHz = 494.6;         // new wheels
inline constexpr double kBendingSymmetricHz = 80.3;       // new wheels
inline constexpr double kBendingAntisymmetricHz = 213.1;  // new wheels
inline constexpr double kSuspendedMassLowHz = 4.0;        // bounce and roll lie in 4–5 Hz
inline constexpr double kSuspendedMassHighHz = 5.0;
inline constexpr double kRigidOnTrackRigidPadsHz = 40.0;    // "≈ 40 Hz"
inline constexpr double kRigidOnTrackElasticPadsHz = 36.0;  // "≈ 36 Hz"
inline constexpr double kRailAntiResonanceRigidPadsHz = 200.0;
inline constexpr double kRailAntiResonanceElasticPadsHz = 150.0;
inline constexpr double kReboundHz = 19.8;
inline constexpr double kReboundStiffGuidanceHz = 34.4;  // k_y = 60 MN/m per box
inline constexpr double kRotorShaftHz = 22.5;
inline constexpr double kNominalSpeedKmh = 71.4;
inline constexpr double kNominalWheelsetTorqueNm = 29443.0;
// Forced response at the adhesion limit, damping degrees 0.1: RMS of the traction force (N),
// motor torque (N m), friction wheel 1 and wheel 2 (N); rigid and elastic pads.
inline constexpr int kForcedRmsCount = 4;
inline constexpr double kForcedRmsRigidPads[kForcedRmsCount] = {1337.0, 351.0, 914.0, 800.0};
inline constexpr double kForcedRmsElasticPads[kForcedRmsCount] = {1445.0, 374.0, 755.0, 634.0};

}  // namespace wheelset::published
