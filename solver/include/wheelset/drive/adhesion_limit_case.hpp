#pragma once
// The reference forced-response case of the thesis (MODEL.md §6): the drive at the adhesion
// limit, excited by the vertical contact forces of the rough track. Our reading, since the
// thesis does not give its operating data: the static friction mu_s is such that the adhesion
// limit transmits exactly the nominal wheelset torque, at the running speed where the motor's
// stationary regime sits on the adhesion limit (constant supply); the vertical contact forces
// are computed at that same speed for the reference roughness.

#include <cstdint>

#include "wheelset/drive/drive_forced_response.hpp"

namespace wheelset {

struct AdhesionLimitCase {
  double static_friction = 0;  // mu_s = mu_0
  double speed_m_s = 0;
  DriveModel model;
  StationaryRegime regime;
  VerticalSpectra loads;
};

/// The reference set at the adhesion limit: a shorthand for an AnalysisCase with operating point
/// adhesion-limit (case/analysis_case.hpp), which is what it builds.
struct AdhesionLimitOptions {
  PadPreset pads = PadPreset::kRigid;
  RailCondition condition = RailCondition::kDry;
  // Drive parameters that override the parameter set's when given.
  std::optional<double> coupling_damping_degree;
  std::optional<double> guidance_damping_degree;
  std::optional<double> guidance_stiffness_n_m;  // k_y per box
  std::optional<double> static_friction;      // mu_s; the nominal-torque adhesion limit if unset
  std::uint64_t seed = 1;
  bool equal_phases = false;
  double line_spacing_hz = 0.25;              // df of the load lines
  double max_frequency_hz = 1000.0;
};
AdhesionLimitCase adhesionLimitCase(const AdhesionLimitOptions& o = {});

}  // namespace wheelset
