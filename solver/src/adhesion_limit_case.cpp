#include "wheelset/adhesion_limit_case.hpp"

#include "wheelset/validation.hpp"

namespace wheelset {

namespace {

// The drive at the nominal speed with the options' damping and guidance.
DriveModel baseModel(const AdhesionLimitOptions& o, const ParameterTable& t, const WheelsetParameters& w) {
  DriveParameters d = DriveParameters::fromTable(t);
  d.coupling_damping_degree = o.coupling_damping_degree.value_or(d.coupling_damping_degree);
  d.guidance_damping_degree = o.guidance_damping_degree.value_or(d.guidance_damping_degree);
  d.guidance_stiffness_n_m = o.guidance_stiffness_n_m.value_or(d.guidance_stiffness_n_m);
  return DriveModel(w, d, MotorParameters::fromTable(t), PolachParameters::fromTable(t, o.condition),
                    ContactParameters::fromTable(t));
}

}  // namespace

AdhesionLimitCase adhesionLimitCase(const AdhesionLimitOptions& o) {
  const ParameterTable& t = o.parameters ? *o.parameters : ParameterTable::reference();
  const WheelsetParameters w = o.wheelset ? *o.wheelset : WheelsetParameters::fromTable(t);
  w.validate();
  const DriveModel base = baseModel(o, t, w);
  const double mu_s = o.static_friction ? *o.static_friction : staticFrictionForNominalAdhesionLimit(base);
  const DriveModel at_nominal_speed = base.withStaticFriction(mu_s);
  DriveParameters d = at_nominal_speed.drive();
  d.speed_m_s = speedAtCreepageRatio(at_nominal_speed, 1.0);
  const DriveModel m = at_nominal_speed.withDrive(d);
  // The balanced regime nearest the adhesion limit.
  const auto regimes = stationaryRegimes(m);
  require(!regimes.empty(), "adhesion_limit", mu_s, "a stationary regime exists at the adhesion limit");
  const double s_adh = m.creep().requireAdhesionLimit(m.speed(), m.staticLoad()).creepage;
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
