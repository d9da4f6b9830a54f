#include "drive_common.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

std::set<std::string> driveOptionNames() { return driveCaseOptionNames(); }

std::set<std::string> driveFlagNames() { return {"json", "undamped"}; }

DriveSetup driveSetup(const Args& a) {
  const AnalysisCase c = caseFromArgs(a, OperatingPointKind::kSpeed, /*forced_options=*/false);
  const ParameterTable t = parameterTable(c);
  return DriveSetup{c, resolveOperatingPoint(c, caseDriveBase(c, t, caseWheelset(c, t)))};
}

}  // namespace wheelset::cli
