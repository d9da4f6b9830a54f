#include "drive_common.hpp"

namespace wheelset::cli {

std::set<std::string> driveOptionNames() { return driveCaseOptionNames(); }

std::set<std::string> driveFlagNames() { return {"json", "undamped"}; }

}  // namespace wheelset::cli
