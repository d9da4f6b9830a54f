#include "wheelset/vertical/track_damping_keys.hpp"

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

std::string padDampingKey(PadPreset p) { return "track.pad_damping_" + std::string(toString(p)); }

const std::vector<OptionalParameterKey>& viscousTrackDampingKeys() {
  static const std::vector<OptionalParameterKey> keys = {
      {padDampingKey(PadPreset::kElastic), kViscousDampingUnit,
       "elastic rail pad viscous damping c_p per metre (replaces the match to the loss factor)"},
      {padDampingKey(PadPreset::kRigid), kViscousDampingUnit,
       "rigid rail pad viscous damping c_p per metre (replaces the match to the loss factor)"},
      {kBallastDampingKey, kViscousDampingUnit,
       "ballast viscous damping c_b per metre of rail (replaces the match to the loss factor)"},
  };
  return keys;
}

const OptionalParameterKey* findViscousTrackDampingKey(const std::string& key) {
  for (const OptionalParameterKey& k : viscousTrackDampingKeys())
    if (k.key == key) return &k;
  return nullptr;
}

std::optional<double> viscousDampingFromTable(const ParameterTable& t, const std::string& key) {
  if (!t.contains(key)) return std::nullopt;
  const double c = t.get(key, kViscousDampingUnit);  // unit and finiteness, naming the key
  requireNonNegative(key, c);
  return c;
}

double resolvedViscousDamping(const ParameterTable& t, const std::string& key, PadPreset pads) {
  const OptionalParameterKey* k = findViscousTrackDampingKey(key);
  require(k != nullptr, key, 0.0, "a viscous track damping key (track.pad_damping_<preset>, track.ballast_damping)");
  if (const auto c = viscousDampingFromTable(t, key)) return *c;
  if (key == kBallastDampingKey) return TrackParameters::fromTable(t, pads, TrackDamping::kViscous).ballast_damping_ns_m2;
  const PadPreset own = key == padDampingKey(PadPreset::kElastic) ? PadPreset::kElastic : PadPreset::kRigid;
  return TrackParameters::fromTable(t, own, TrackDamping::kViscous).pad_damping_ns_m2;
}

ParameterTable withViscousDamping(const ParameterTable& t, const std::string& key, double value) {
  const OptionalParameterKey* k = findViscousTrackDampingKey(key);
  require(k != nullptr, key, value, "a viscous track damping key (track.pad_damping_<preset>, track.ballast_damping)");
  if (t.contains(key)) return t.with(key, value);
  ParameterEntry e;
  e.value = value;
  e.unit = k->unit;
  e.source = "user";
  e.meaning = k->meaning;
  return t.withAdded(key, e);
}

}  // namespace wheelset
