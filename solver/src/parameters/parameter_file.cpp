#include "wheelset/parameters/parameter_file.hpp"

#include <set>

#include "wheelset/contact/creep_force.hpp"
#include "wheelset/drive/drive_model.hpp"
#include "wheelset/drive/start_up.hpp"
#include "wheelset/vertical/track.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/vertical/vertical_vehicle.hpp"

namespace wheelset {

namespace {
// Documentation-only keys: the sleeper spacing explains m_s (half-sleeper mass / spacing); the
// continuous support of the track model has no spacing.
const std::set<std::string> kDocumentationKeys = {"track.sleeper_spacing"};
}  // namespace

void validateParameterFile(const ParameterTable& t) {
  const ParameterTable copy = t;  // fresh usage record
  WheelsetParameters::fromTable(copy);
  SuspensionParameters::fromTable(copy);
  ContactParameters::fromTable(copy);
  for (PadPreset p : {PadPreset::kElastic, PadPreset::kRigid}) TrackParameters::fromTable(copy, p, TrackDamping::kHysteretic);
  DriveParameters::fromTable(copy);
  MotorParameters::fromTable(copy);
  for (RailCondition c : {RailCondition::kDry, RailCondition::kWet}) PolachParameters::fromTable(copy, c);
  // The drive on a converter (MODEL.md §5b).
  SupplyParameters::fromTable(copy, 0.0);
  TractionCharacteristic::fromTable(copy);
  ControlParameters::fromTable(copy);
  TorqueHarmonics::fromTable(copy);
  TrainParameters::fromTable(copy);
  for (const std::string& key : copy.unusedKeys()) {
    if (kDocumentationKeys.count(key)) continue;
    throw ValidationError(copy.origin() + ":" + std::to_string(copy.entry(key).line) + " " + key, "(unknown key)",
                          "every key is a parameter of a model");
  }
}

}  // namespace wheelset
