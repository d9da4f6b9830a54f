#include "wheelset/drive/adhesion_limit_case.hpp"

#include "wheelset/case/case_models.hpp"

namespace wheelset {

AdhesionLimitCase adhesionLimitCase(const AdhesionLimitOptions& o) {
  AnalysisCase c;
  c.pads = o.pads;
  c.rail_condition = o.condition;
  c.coupling_damping_degree = o.coupling_damping_degree;
  c.guidance_damping_degree = o.guidance_damping_degree;
  c.guidance_stiffness_n_m = o.guidance_stiffness_n_m;
  c.static_friction = o.static_friction;
  c.seed = o.seed;
  c.equal_phases = o.equal_phases;
  c.line_spacing_hz = o.line_spacing_hz;
  c.max_frequency_hz = o.max_frequency_hz;
  CaseModels m = assembleCase(c);
  return AdhesionLimitCase{m.static_friction, m.speed_m_s, m.model, m.regime, std::move(m.loads)};
}

}  // namespace wheelset
