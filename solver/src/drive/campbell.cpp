#include "wheelset/drive/campbell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "wheelset/drive/torque_response.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

void CampbellOptions::validate() const {
  requireFinite("speeds.min", speed_min_m_s);
  require(speed_min_m_s >= DriveParameters::kMinRunningSpeed_m_s, "speeds.min", speed_min_m_s,
          "speeds.min >= " + formatValue(DriveParameters::kMinRunningSpeed_m_s) + " m/s (the creep model's rolling contact)");
  requireFinite("speeds.max", speed_max_m_s);
  require(speed_max_m_s > speed_min_m_s, "speeds.max", speed_max_m_s, "speeds.max > speeds.min");
  require(speeds >= 2 && speeds <= kMaxSpeeds, "speeds.count", speeds,
          "2 <= speeds.count <= " + std::to_string(kMaxSpeeds));
  requireFinite("adhesion_margin", adhesion_margin);
  require(adhesion_margin > 0 && adhesion_margin < 0.5, "adhesion_margin", adhesion_margin, "0 < adhesion_margin < 0.5");
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ControlledRegime regimeAt(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                          double v, double margin, bool& limited) {
  limited = false;
  try {
    return controlledRegime(base, motor, demand, v);
  } catch (const ValidationError& e) {
    if (!e.outsideDomain() || e.field() != "speed") throw;
  }
  // The demand is above the adhesion limit here: the regime an anti-slip control holds.
  DriveParameters d = base.drive();
  d.speed_m_s = v;
  const DriveModel m = base.withDrive(d);
  const auto adh = m.creep().adhesionLimit(v, m.staticLoad());
  requireInDomain(adh.found, "speed", v, "a creep curve with an adhesion maximum at this speed");
  limited = true;
  return controlledRegimeAtTorque(base, motor, (1.0 - margin) * 2.0 * m.wheelRadius() * adh.force_n, v);
}

// The oscillatory modes named after the groups of their kinetic energy (rotor + rigid rotation,
// torsion 1, torsion 2, rebound), each group at most once: the pairs of largest share first. When
// the creep forces clamp the wheels (dry rail, low speed) two modes may both be mostly rotor, and
// the per-mode `kind` names them alike; here the second takes the group it shares most with.
std::vector<std::pair<std::size_t, int>> assignModes(const StabilityResult& st) {
  // A mode with less than this share in a group does not stand for it.
  constexpr double kMinParticipation = 0.1;
  struct Pair {
    double share;
    std::size_t mode;
    int group;
  };
  std::vector<Pair> pairs;
  for (std::size_t m = 0; m < st.modes.size(); ++m)
    if (st.modes[m].eigenvalue.imag() > 0)
      for (int g = 0; g < kCampbellModes; ++g)
        if (st.modes[m].participation[g] >= kMinParticipation) pairs.push_back({st.modes[m].participation[g], m, g});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.share > b.share; });
  std::vector<std::pair<std::size_t, int>> out;
  std::vector<bool> mode_taken(st.modes.size(), false), group_taken(kCampbellModes, false);
  for (const Pair& p : pairs) {
    if (mode_taken[p.mode] || group_taken[p.group]) continue;
    mode_taken[p.mode] = group_taken[p.group] = true;
    out.emplace_back(p.mode, p.group);
  }
  return out;
}

}  // namespace

CampbellPoint campbellPoint(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                            const TorqueHarmonics& harmonics, double speed_m_s, double adhesion_margin) {
  CampbellPoint p;
  p.speed_m_s = speed_m_s;
  const ControlledRegime c = regimeAt(base, motor, demand, speed_m_s, adhesion_margin, p.adhesion_limited);
  p.demand_wheelset_torque_nm = c.regime.motor_torque_nm;
  p.supply_frequency_hz = c.supply_frequency_hz;
  p.slip_frequency_hz = c.slip_frequency_hz;
  p.supply_voltage_v = c.supply_voltage_v;
  p.creepage = c.regime.creepage;
  const LinearDrive lin = linearise(c.model, c.regime);
  const StabilityResult st = linearStability(c.model, lin);
  p.mode_hz.fill(kNaN);
  p.damping_ratio.fill(kNaN);
  for (const auto& [mode, group] : assignModes(st)) {
    p.mode_hz[group] = st.modes[mode].frequency_hz;
    p.damping_ratio[group] = st.modes[mode].damping_ratio;
  }
  const TorqueFrequencyResponse h(c.model, lin);
  const double mean_shaft_torque = c.regime.motor_torque_nm / c.model.gearRatio();
  const double amplitude[kHarmonicOrders] = {harmonics.order6_amplitude, harmonics.order12_amplitude};
  for (int k = 0; k < kHarmonicOrders; ++k) {
    HarmonicResponse& r = p.harmonic[k];
    r.frequency_hz = kHarmonicOrder[k] * c.supply_frequency_hz;
    r.torque_amplitude_nm = amplitude[k] * mean_shaft_torque;
    const auto z = h(r.frequency_hz);
    r.traction_amplitude_n = std::abs(z[0]) * r.torque_amplitude_nm;
    r.coupling_amplitude_nm = std::abs(z[kCouplingTorqueChannel]) * r.torque_amplitude_nm;
    r.friction_amplitude_n = std::max(std::abs(z[2]), std::abs(z[3])) * r.torque_amplitude_nm;
  }
  return p;
}

namespace {

// f_mode - k f1 at a point; NaN when the mode is not oscillatory there.
double detuning(const CampbellPoint& p, int mode, int order) {
  return p.mode_hz[mode] - kHarmonicOrder[order] * p.supply_frequency_hz;
}

}  // namespace

CampbellDiagram campbellDiagram(const DriveModel& base, const SupplyMotor& motor, const TractionCharacteristic& demand,
                                const TorqueHarmonics& harmonics, const CampbellOptions& o) {
  o.validate();
  demand.validate();
  harmonics.validate();
  CampbellDiagram out;
  const auto point = [&](double v) {
    checkCancelled("the Campbell diagram");
    return campbellPoint(base, motor, demand, harmonics, v, o.adhesion_margin);
  };
  for (int n = 0; n < o.speeds; ++n)
    out.points.push_back(point(o.speed_min_m_s + (o.speed_max_m_s - o.speed_min_m_s) * n / (o.speeds - 1)));
  // Crossings: a sign change of f_mode - k f1 between neighbours, refined by bisection in V to
  // kCrossingSpeedTol (each step a fresh regime, linearisation and eigen-solution).
  constexpr double kCrossingSpeedTol_m_s = 1e-7;  // far below any speed a designer reads
  for (std::size_t n = 0; n + 1 < out.points.size(); ++n)
    for (int mode = 0; mode < kCampbellModes; ++mode)
      for (int order = 0; order < kHarmonicOrders; ++order) {
        double g_lo = detuning(out.points[n], mode, order), g_hi = detuning(out.points[n + 1], mode, order);
        if (!std::isfinite(g_lo) || !std::isfinite(g_hi) || (g_lo > 0) == (g_hi > 0)) continue;
        double lo = out.points[n].speed_m_s, hi = out.points[n + 1].speed_m_s;
        CampbellPoint at = out.points[n];
        while (hi - lo > kCrossingSpeedTol_m_s) {
          const double mid = 0.5 * (lo + hi);
          at = point(mid);
          const double g = detuning(at, mode, order);
          if (!std::isfinite(g)) break;  // the mode stops oscillating inside the interval
          ((g > 0) == (g_lo > 0) ? lo : hi) = mid;
          if ((g > 0) == (g_lo > 0)) g_lo = g; else g_hi = g;
        }
        if (!std::isfinite(detuning(at, mode, order))) continue;
        CampbellCrossing c;
        c.order = kHarmonicOrder[order];
        c.mode = kCampbellModeNames[mode];
        c.speed_m_s = at.speed_m_s;
        c.frequency_hz = at.mode_hz[mode];
        c.supply_frequency_hz = at.supply_frequency_hz;
        c.damping_ratio = at.damping_ratio[mode];
        c.adhesion_limited = at.adhesion_limited;
        c.response = at.harmonic[order];
        out.crossings.push_back(c);
      }
  std::sort(out.crossings.begin(), out.crossings.end(),
            [](const CampbellCrossing& a, const CampbellCrossing& b) { return a.speed_m_s < b.speed_m_s; });
  const auto consider = [&](double amplitude, double v, int order) {
    if (amplitude > out.peak_traction_amplitude_n) {
      out.peak_traction_amplitude_n = amplitude;
      out.peak_speed_m_s = v;
      out.peak_order = order;
    }
  };
  for (const CampbellPoint& p : out.points)
    for (int k = 0; k < kHarmonicOrders; ++k) consider(p.harmonic[k].traction_amplitude_n, p.speed_m_s, kHarmonicOrder[k]);
  for (const CampbellCrossing& c : out.crossings) consider(c.response.traction_amplitude_n, c.speed_m_s, c.order);
  return out;
}

}  // namespace wheelset
