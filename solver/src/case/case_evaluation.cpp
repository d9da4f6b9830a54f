#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/case/case_evaluation.hpp"

#include <algorithm>
#include <cstdio>

#include "wheelset/case/bifurcation.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

const std::vector<OutputCostInfo>& outputCosts() {
  using C = OutputCost;
  // typical_seconds: `wheelset study --operating-point adhesion-limit --pads elastic --variable
  // seed=1:1:1 --threads 1 --outputs <one output of the class>`, the study's wall time, median of
  // 5 runs on the reference machine with a build running beside it (2 cores, 2026-12-17):
  // 0.011, 0.011, 0.015 (contact force) to 0.035 (axle box, the whole vertical response), 0.031
  // and 0.161 s. The cheaper classes are dominated by resolving the operating point (mu_s at the
  // adhesion limit).
  static const std::vector<OutputCostInfo> t = {
      {C::kStationary, "stationary regime", "the stationary regime at the operating point", 0.01},
      {C::kEigenvalues, "linear eigenvalues", "the stationary regime and the linearised drive's eigenvalues", 0.01},
      {C::kVerticalLoads, "vertical loads", "the stationary regime and the vertical wheel-rail response spectra", 0.03},
      {C::kLinearForcedResponse, "linearised forced response",
       "the vertical loads and the drive's linearised (frequency-domain) forced response", 0.03},
      {C::kCampbellDiagram, "Campbell diagram",
       "the drive's controlled regime, eigenvalues and harmonic responses at 200 speeds of the traction "
       "characteristic (5-120 km/h) and the crossings' bisections", 0.05},
      {C::kTimeIntegration, "time-domain integration",
       "the vertical loads and the drive's nonlinear time integration (RK4) over the record; "
       "its time grows with duration_s and 1 / time_step_s", 0.16},
      // Measured as above on the descending regime at creepage ratio 5, mu_s 0.29585, zeta_y 0.0119
      // (a subcritical guidance Hopf point: its cycles continued, 246 of 1348 RK4 steps each):
      // 8.4-9.6 s beside other work; 0.005 s when no cycle branch is continued.
      {C::kBifurcation, "bifurcation (continuation)",
       "the regime continued in the coupling and in the guidance damping degree from 0.5 down to 0 (its "
       "Hopf points and their first Lyapunov coefficients) and, at a subcritical Hopf point, the limit "
       "cycles born there continued through their fold: about 0.005 s without, seconds with a cycle branch", 9.0},
  };
  return t;
}

const OutputCostInfo& info(OutputCost c) { return outputCosts()[static_cast<std::size_t>(c)]; }

const std::vector<CaseOutputInfo>& caseOutputs() {
  using O = CaseOutput;
  using C = OutputCost;
  static const std::vector<CaseOutputInfo> t = {
      {O::kTractionForceRms, "traction_force_rms_n", "N",
       "RMS of the traction-force variation, linearised", C::kLinearForcedResponse},
      {O::kMotorTorqueRms, "motor_torque_rms_nm", "N*m",
       "RMS of the motor torque at the wheelset, linearised", C::kLinearForcedResponse},
      {O::kFrictionWheel1Rms, "friction_wheel1_rms_n", "N",
       "RMS of the friction force, wheel 1, linearised", C::kLinearForcedResponse},
      {O::kFrictionWheel2Rms, "friction_wheel2_rms_n", "N",
       "RMS of the friction force, wheel 2, linearised", C::kLinearForcedResponse},
      {O::kTractionForceRmsTime, "traction_force_rms_time_n", "N", "RMS of the traction-force variation, time domain",
       C::kTimeIntegration},
      {O::kMotorTorqueRmsTime, "motor_torque_rms_time_nm", "N*m",
       "RMS of the motor torque at the wheelset, time domain",
       C::kTimeIntegration},
      {O::kFrictionWheel1RmsTime, "friction_wheel1_rms_time_n", "N", "RMS of the friction force, wheel 1, time domain",
       C::kTimeIntegration},
      {O::kFrictionWheel2RmsTime, "friction_wheel2_rms_time_n", "N", "RMS of the friction force, wheel 2, time domain",
       C::kTimeIntegration},
      {O::kContactForceWheel1Rms, "contact_force_wheel1_rms_n", "N",
       "RMS of the contact-force variation, wheel 1", C::kVerticalLoads},
      {O::kContactForceWheel2Rms, "contact_force_wheel2_rms_n", "N",
       "RMS of the contact-force variation, wheel 2", C::kVerticalLoads},
      {O::kAxleBoxAccelerationWheel1Rms, "axle_box_acceleration_wheel1_rms_m_s2", "m/s^2",
       "axle-box acceleration RMS, wheel 1", C::kVerticalLoads},
      {O::kAxleBoxAccelerationWheel2Rms, "axle_box_acceleration_wheel2_rms_m_s2", "m/s^2",
       "axle-box acceleration RMS, wheel 2", C::kVerticalLoads},
      {O::kStabilityMargin, "stability_margin_per_s", "1/s",
       "largest real part of the linearised drive's eigenvalues", C::kEigenvalues},
      {O::kReboundFrequency, "rebound_frequency_hz", "Hz", "damped frequency of the rebound mode", C::kEigenvalues},
      {O::kTorsionFrequency, "torsion_frequency_hz", "Hz",
       "damped frequency of the first torsion mode", C::kEigenvalues},
      {O::kStationaryCreepage, "stationary_creepage", "1", "creepage of the stationary regime", C::kStationary},
      {O::kEfficiency, "efficiency", "1", "efficiency of the driving wheelset, 1 - s", C::kStationary},
      {O::kStaticFriction, "static_friction", "1", "static friction mu_s in use", C::kStationary},
      {O::kSpeed, "speed_m_s", "m/s", "running speed of the operating point", C::kStationary},
      {O::kCouplingTorqueRms, "coupling_torque_rms_nm", "N*m",
       "RMS of the torque the coupling transmits, at the wheelset, linearised", C::kLinearForcedResponse},
      {O::kCouplingTorqueRmsTime, "coupling_torque_rms_time_nm", "N*m",
       "RMS of the torque the coupling transmits, at the wheelset, time domain", C::kTimeIntegration},
      {O::kStaticTractionForce, "static_traction_force_n", "N",
       "traction force 2F of the stationary regime, carried by the guidance", C::kStationary},
      {O::kStaticGuidanceDeflection, "static_guidance_deflection_m", "m",
       "static deflection of the guidance under the stationary traction force, 2F / (2 k_y)", C::kStationary},
      {O::kReboundRealPart, "rebound_real_part_per_s", "1/s", "real part of the rebound mode's eigenvalue", C::kEigenvalues},
      {O::kTorsionRealPart, "torsion_real_part_per_s", "1/s",
       "real part of the first torsion mode's eigenvalue", C::kEigenvalues},
      {O::kHarmonicTractionPeak, "harmonic_traction_force_peak_n", "N",
       "largest linearised traction-force amplitude from the converter's 6 f1 and 12 f1 torque harmonics along the "
       "traction characteristic, 5-120 km/h", C::kCampbellDiagram},
      {O::kHarmonicCouplingPeak, "harmonic_coupling_torque_peak_nm", "N*m",
       "largest linearised coupling-torque amplitude (at the wheelset) from those harmonics, 5-120 km/h",
       C::kCampbellDiagram},
      {O::kTorsionCrossingSpeed, "torsion_crossing_speed_m_s", "m/s",
       "lowest speed at which 6 f1 crosses the first torsion mode (a critical speed)", C::kCampbellDiagram},
      {O::kTorsionCrossingCoupling, "torsion_crossing_coupling_torque_nm", "N*m",
       "linearised coupling-torque amplitude at that crossing", C::kCampbellDiagram},
      {O::kCoexistenceMargin, "coexistence_margin", "1",
       "smaller of the coupling's and the guidance's coexistence margins: > 0, a disturbance of any size decays; "
       "< 0, a large enough one tips the drive into a stick-slip limit cycle (or the regime is unstable)",
       C::kBifurcation},
      {O::kCoexistenceMarginCoupling, "coexistence_margin_coupling", "1",
       "coupling damping degree minus the degree above which every disturbance decays (its Hopf point, or "
       "the fold of the cycles born at a subcritical one); the degree itself without a Hopf point in [0, 0.5], "
       "-1 when the regime is unstable at every degree there", C::kBifurcation},
      {O::kCoexistenceMarginGuidance, "coexistence_margin_guidance", "1",
       "guidance damping degree minus the degree above which every disturbance decays (idem)", C::kBifurcation},
  };
  return t;
}

const CaseOutputInfo& info(CaseOutput o) { return caseOutputs()[static_cast<std::size_t>(o)]; }

CaseOutput parseCaseOutput(const std::string& name, const std::string& field) {
  std::string known;
  for (const auto& i : caseOutputs()) {
    if (name == i.name) return i.output;
    known += (known.empty() ? "" : ", ") + std::string(i.name);
  }
  throw ValidationError(field, "'" + name + "'", field + " is one of " + known);
}

bool linearOutputsDescribeSteadyState(double margin) { return margin <= 0; }

std::string unstableRegimeWarning(double margin, const std::vector<std::string>& outputs) {
  std::string names;
  for (const std::string& n : outputs) {
    if (!names.empty()) names += ", ";
    names += n;
  }
  char value[32];
  std::snprintf(value, sizeof value, "%+.3g", margin);
  std::string w = "the stationary regime is unstable (stability_margin_per_s = ";
  w += value;
  w += " 1/s > 0): the linearised outputs";
  if (!names.empty()) {
    w += " (";
    w += names;
    w += ")";
  }
  w += " describe no steady state, since a disturbance about this regime grows; linearised outputs need a "
       "stable regime (stability_margin_per_s <= 0). Use the time-domain outputs (*_rms_time_*, forced "
       "--method time) or the free-motion and bifurcation analyses (limit cycles) instead";
  return w;
}

namespace {

// Whether an output of that cost class is among the outputs.
bool costs(const std::vector<CaseOutput>& outputs, OutputCost c) {
  return std::any_of(outputs.begin(), outputs.end(), [&](CaseOutput o) { return info(o).cost == c; });
}

bool needs(const std::vector<CaseOutput>& outputs, CaseOutput lo, CaseOutput hi) {
  return std::any_of(outputs.begin(), outputs.end(), [&](CaseOutput o) { return o >= lo && o <= hi; });
}

// The fields the vertical loads depend on, as text: equal keys give equal loads.
std::string loadsKey(const AnalysisCase& c, double speed) {
  nlohmann::json j = c.toJson();
  for (const char* drive_only : {"coupling_damping_degree", "guidance_damping_degree", "guidance_stiffness_n_m", "motor",
                                 "stator_resistance_ratio", "operating_point", "static_friction", "creepage_ratio",
                                 "speed_m_s", "duration_s", "transient_s", "time_step_s", "rail_condition"})
    j.erase(drive_only);
  // Torsion modal damping off (drive_undamped) does not touch the vertical model either.
  j.erase("drive_undamped");
  j["resolved_speed_m_s"] = formatValue(speed);  // exact, shortest round-trip form
  return j.dump();
}

}  // namespace

CaseEvaluation CaseEvaluator::evaluate(const AnalysisCase& c, const std::vector<CaseOutput>& outputs) {
  checkCancelled("the case evaluator");
  c.validate();
  std::string context = "operating point " + std::string(toString(c.operating_point));
  try {
    return evaluateValid(c, outputs, context);
  } catch (NumericalError& e) {
    e.addContext(context);  // which case: a study's or a batch's row says which one failed and where
    throw;
  }
}

CaseEvaluation CaseEvaluator::evaluateValid(const AnalysisCase& c, const std::vector<CaseOutput>& outputs,
                                            std::string& context) {
  using O = CaseOutput;
  const ParameterTable t = parameterTable(c);
  const WheelsetParameters w = caseWheelset(c, t);
  const OperatingPointResult op = resolveOperatingPoint(c, caseDriveBase(c, t, w));
  context += " at " + formatValue(op.speed_m_s) + " m/s, mu_s " + formatValue(op.static_friction);
  CaseEvaluation e;
  e.static_friction = op.static_friction;
  e.speed_m_s = op.speed_m_s;
  e.regime = op.regime;
  e.model = op.model.description();
  // The work each output's cost class names (caseOutputs()), done once for all that need it.
  const bool need_linear = costs(outputs, OutputCost::kLinearForcedResponse);
  const bool need_time = costs(outputs, OutputCost::kTimeIntegration);
  const bool need_loads = need_linear || need_time || costs(outputs, OutputCost::kVerticalLoads);
  if (need_loads) {
    // The contact forces drive everything but the axle-box outputs.
    const bool full = needs(outputs, O::kAxleBoxAccelerationWheel1Rms, O::kAxleBoxAccelerationWheel2Rms);
    const std::string key = loadsKey(c, op.speed_m_s);
    if (loads_ && key == loads_key_ && (loads_full_ || !full)) {
      ++reused_;
    } else {
      const std::string x_key = excitationKey(c, op.speed_m_s);
      if (!phasors_ || x_key != phasors_key_) {
        phasors_ = casePhasors(c, op.speed_m_s);
        phasors_key_ = x_key;
      }
      loads_ = responseSpectra(caseVertical(c, t, w), *phasors_, /*contact_only=*/!full, vertical_workspace_);
      loads_key_ = key;
      loads_full_ = full;
      ++computed_;
    }
  }
  if (torque_harmonics_ && (need_linear || need_time)) {
    e.harmonics = TorqueHarmonics::fromTable(t);
    e.supply_frequency_hz = fixedSupplyFrequency(op.model, caseSupplyMotor(c, t).polePairs());
  }
  if (need_linear) {
    e.linear = linearForcedResponse(op.model, op.regime, *loads_, 1.0, keep_spectra_);
    if (e.harmonics)
      addTorqueHarmonics(*e.linear, torqueHarmonicLines(op.model, op.regime, *e.harmonics, e.supply_frequency_hz));
    // The regime's stability from the eigen-decomposition the frequency response already made
    // (equal to linearStability's max_real_part: the same solve of the same matrix).
    if (!linearOutputsDescribeSteadyState(e.linear->regime_max_real_part)) {
      std::vector<std::string> names;
      for (CaseOutput o : outputs)
        if (info(o).cost == OutputCost::kLinearForcedResponse) names.emplace_back(info(o).name);
      e.warnings.push_back(unstableRegimeWarning(e.linear->regime_max_real_part, names));
    }
  }
  if (need_time) {
    ForcedResponseOptions time_options = caseTimeOptions(c);
    time_options.spectra = keep_spectra_;  // an output needs the RMS only
    time_options.harmonics = e.harmonics;
    time_options.supply_frequency_hz = e.supply_frequency_hz;
    e.time = forcedResponse(op.model, op.regime, *loads_, time_options);
  }
  if (costs(outputs, OutputCost::kEigenvalues)) e.stability = linearStability(op.model, op.regime);
  std::optional<CampbellDiagram> campbell;
  const CampbellCrossing* torsion_crossing = nullptr;
  double coupling_peak = 0;
  if (costs(outputs, OutputCost::kCampbellDiagram)) {
    campbell = campbellDiagram(caseDriveBase(c, t, w), caseSupplyMotor(c, t), TractionCharacteristic::fromTable(t),
                               TorqueHarmonics::fromTable(t), CampbellOptions{});
    for (const CampbellPoint& p : campbell->points)
      for (const HarmonicResponse& h : p.harmonic) coupling_peak = std::max(coupling_peak, h.coupling_amplitude_nm);
    for (const CampbellCrossing& x : campbell->crossings) {
      coupling_peak = std::max(coupling_peak, x.response.coupling_amplitude_nm);
      if (!torsion_crossing && x.order == 6 && x.mode == "torsion 1") torsion_crossing = &x;
    }
  }
  // The coexistence margin: one computation for the three outputs of its class. A failure
  // names the outputs asked for (the evaluator's context adds the operating point).
  std::optional<CoexistenceMargin> coexistence;
  if (costs(outputs, OutputCost::kBifurcation)) {
    try {
      coexistence = coexistenceMargin(c);
    } catch (const NumericalError& err) {
      std::string names;
      for (CaseOutput o : outputs)
        if (info(o).cost == OutputCost::kBifurcation) names += (names.empty() ? "" : ", ") + std::string(info(o).name);
      throw NumericalError(names, "could not be computed: " + err.failed() + (err.why().empty() ? "" : " " + err.why()) +
                                      (err.context().empty() ? "" : " (" + err.context() + ")"));
    }
  }
  for (CaseOutput o : outputs) {
    double v = 0;
    switch (o) {
      case O::kTractionForceRms: case O::kMotorTorqueRms: case O::kFrictionWheel1Rms: case O::kFrictionWheel2Rms:
        v = e.linear->rms[static_cast<int>(o) - static_cast<int>(O::kTractionForceRms)];
        break;
      case O::kTractionForceRmsTime: case O::kMotorTorqueRmsTime: case O::kFrictionWheel1RmsTime:
      case O::kFrictionWheel2RmsTime:
        v = e.time->channels[static_cast<int>(o) - static_cast<int>(O::kTractionForceRmsTime)].rms;
        break;
      case O::kCouplingTorqueRms: v = e.linear->rms[kCouplingTorqueChannel]; break;
      case O::kCouplingTorqueRmsTime: v = e.time->channels[kCouplingTorqueChannel].rms; break;
      case O::kContactForceWheel1Rms: v = loads_->rms(VerticalOutput::kContactForce, 0); break;
      case O::kContactForceWheel2Rms: v = loads_->rms(VerticalOutput::kContactForce, 1); break;
      case O::kAxleBoxAccelerationWheel1Rms: v = loads_->rms(VerticalOutput::kAxleBoxAcceleration, 0); break;
      case O::kAxleBoxAccelerationWheel2Rms: v = loads_->rms(VerticalOutput::kAxleBoxAcceleration, 1); break;
      case O::kStabilityMargin: v = e.stability->max_real_part; break;
      case O::kReboundFrequency:
      case O::kTorsionFrequency:
      case O::kReboundRealPart:
      case O::kTorsionRealPart: {
        const bool rebound = o == O::kReboundFrequency || o == O::kReboundRealPart;
        const char* kind = rebound ? "rebound" : "torsion 1";
        const DriveEigenmode* m = e.stability->mode(kind);
        if (m == nullptr)
          throw NumericalError(std::string(info(o).name),
                               std::string("does not exist: the linearised drive has no oscillatory ") + kind +
                                   " mode at this operating point (its eigenvalues are real: overdamped)");
        v = o == O::kReboundFrequency || o == O::kTorsionFrequency ? m->frequency_hz : m->eigenvalue.real();
        break;
      }
      case O::kStationaryCreepage: v = op.regime.creepage; break;
      case O::kEfficiency: v = op.regime.efficiency; break;
      case O::kStaticFriction: v = op.static_friction; break;
      case O::kSpeed: v = op.speed_m_s; break;
      case O::kStaticTractionForce: v = 2.0 * op.regime.friction_force_n; break;
      // The fixed point's rebound displacement: the balance 2 k_y x_0 = F_1 + F_2 solved by the regime.
      case O::kStaticGuidanceDeflection: v = op.regime.state[DriveModel::kRebound]; break;
      case O::kHarmonicTractionPeak: v = campbell->peak_traction_amplitude_n; break;
      case O::kHarmonicCouplingPeak: v = coupling_peak; break;
      case O::kTorsionCrossingSpeed:
      case O::kTorsionCrossingCoupling:
        if (torsion_crossing == nullptr)
          throw NumericalError(std::string(info(o).name),
                               "does not exist: 6 f1 does not cross the first torsion mode between 5 and 120 km/h "
                               "(or that mode is overdamped there)");
        v = o == O::kTorsionCrossingSpeed ? torsion_crossing->speed_m_s : torsion_crossing->response.coupling_amplitude_nm;
        break;
      case O::kCoexistenceMargin: v = coexistence->margin; break;
      case O::kCoexistenceMarginCoupling: v = coexistence->coupling.margin; break;
      case O::kCoexistenceMarginGuidance: v = coexistence->guidance.margin; break;
    }
    requireFiniteResult(info(o).name, v, "of the case");
    e.values[info(o).name] = v;
  }
  return e;
}

}  // namespace wheelset
