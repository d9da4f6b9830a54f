#pragma once
// The converter-fed drive of a case (MODEL.md §5b) for the tests of traction control, the
// Campbell diagram and the start-up: the case's parameter table, wheelset, drive at its nominal
// speed, motor on the converter, and the traction characteristic, controllers, harmonics, train
// and loads read from the table.

#include <utility>

#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/traction_control.hpp"

namespace wheelset {

struct ConverterCase {
  AnalysisCase c;
  ParameterTable t;
  WheelsetParameters w;
  DriveModel base;
  SupplyMotor motor;
  explicit ConverterCase(AnalysisCase ca)
      : c(std::move(ca)), t(parameterTable(c)), w(caseWheelset(c, t)), base(caseDriveBase(c, t, w)),
        motor(caseSupplyMotor(c, t)) {}
  /// The set's nominal torque and speed with starting-torque ratio r.
  TractionCharacteristic demand(double ratio) const {
    const MotorParameters m = MotorParameters::fromTable(t);
    return TractionCharacteristic{m.nominal_wheelset_torque_nm, m.nominal_speed_m_s, ratio};
  }
  ControlParameters control() const { return ControlParameters::fromTable(t); }
  TorqueHarmonics harmonics() const { return TorqueHarmonics::fromTable(t); }
  TrainParameters train() const { return TrainParameters::fromTable(t); }
  LoadLinesAtSpeed loads() const { return caseLoadLines(c, caseVertical(c, t, w)); }
};

/// The reference case at a given speed (the set's mu_0, dry 0.55, not a calibrated one).
inline AnalysisCase dryConverterCase() {
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kSpeed;
  return c;
}

/// The same on a wet rail with static friction mu_s.
inline AnalysisCase wetConverterCase(double mu_s = 0.30) {
  AnalysisCase c = dryConverterCase();
  c.rail_condition = RailCondition::kWet;
  c.static_friction = mu_s;
  return c;
}

/// The model at running speed V.
inline DriveModel atSpeed(const DriveModel& m, double v) {
  DriveParameters d = m.drive();
  d.speed_m_s = v;
  return m.withDrive(d);
}

}  // namespace wheelset
