#include "wheelset/adhesion_limit_case.hpp"

#include "wheelset/validation.hpp"

namespace wheelset {

namespace {

DriveModel buildModel(const AdhesionLimitOptions& o, const WheelsetParameters& w, double mu_s) {
  const ParameterTable& t = ParameterTable::reference();
  DriveParameters d = DriveParameters::fromTable(t);
  d.coupling_damping_degree = o.coupling_damping_degree;
  d.guidance_damping_degree = o.guidance_damping_degree;
  d.guidance_stiffness_n_m = o.guidance_stiffness_n_m;
  const DriveModel at_nominal_speed = DriveModel::reference(o.condition, mu_s, &d, &w);
  d.speed_m_s = speedAtCreepageRatio(at_nominal_speed, 1.0);
  return at_nominal_speed.withDrive(d);
}

}  // namespace

AdhesionLimitCase adhesionLimitCase(const AdhesionLimitOptions& o) {
  const ParameterTable& t = ParameterTable::reference();
  WheelsetParameters w = WheelsetParameters::fromTable(t);
  if (o.crown_position_m) w.crown_position_m = *o.crown_position_m;
  w.validate();
  const double mu_s = o.static_friction ? *o.static_friction : staticFrictionForNominalAdhesionLimit(o.condition, &w);
  DriveModel m = buildModel(o, w, mu_s);
  // The balanced regime nearest the adhesion limit.
  const auto regimes = stationaryRegimes(m);
  require(!regimes.empty(), "adhesion_limit", mu_s, "a stationary regime exists at the adhesion limit");
  const double s_adh = m.creep().adhesionLimit(m.speed(), m.staticLoad()).creepage;
  const StationaryRegime* r = &regimes.front();
  for (const auto& g : regimes)
    if (std::abs(g.creepage - s_adh) < std::abs(r->creepage - s_adh)) r = &g;
  // Vertical contact forces at the drive's running speed.
  const VerticalInteraction vertical(w, SuspensionParameters::fromTable(t), ContactParameters::fromTable(t),
                                     TrackParameters::fromTable(t, o.pads, TrackDamping::kHysteretic));
  const RoughnessLines lines =
      roughnessLines(RoughnessExcitation::reference(), m.speed(), LineGrid{o.line_spacing_hz, o.max_frequency_hz});
  const RailPhases phases = drawPhases(lines.frequency_hz.size(), PhaseOptions{o.seed, o.equal_phases});
  return AdhesionLimitCase{mu_s, m.speed(), m, *r, responseSpectra(vertical, lines, phases)};
}

}  // namespace wheelset
