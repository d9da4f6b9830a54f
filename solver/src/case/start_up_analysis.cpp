// The start-up of a case's locomotive on its rail (MODEL.md §5b): the report behind
// `wheelset start-up` and the server's start-up job.
#include <cmath>
#include <iterator>
#include <map>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::analyses {

namespace {

constexpr double kKmhPerMPerS = 3.6;

// The time at which the recorded speed first reaches V (linear between samples); NaN if never.
double timeAtSpeed(const StartUpHistory& h, double v) {
  for (std::size_t k = 1; k < h.speed_m_s.size(); ++k)
    if (h.speed_m_s[k - 1] < v && h.speed_m_s[k] >= v) {
      const double w = (v - h.speed_m_s[k - 1]) / (h.speed_m_s[k] - h.speed_m_s[k - 1]);
      return h.time_s[k - 1] + w * (h.time_s[k] - h.time_s[k - 1]);
    }
  return std::nan("");
}

}  // namespace

StartUpOptions startUpOptions(const AnalysisCase& c, const AnalysisOptions& o) {
  StartUpOptions s;
  s.start_speed_m_s = o.number("from-speed", s.start_speed_m_s);
  s.target_speed_m_s = o.number("to-speed", s.target_speed_m_s);
  s.max_duration_s = o.number("max-duration", s.max_duration_s);
  s.output_rate_hz = o.number("output-rate", s.output_rate_hz);
  s.burst_amplitude_n = o.number("burst-threshold", s.burst_amplitude_n);
  s.anti_slip = o.onOff("anti-slip", true);
  s.harmonics = o.onOff("harmonics", true);
  s.rough_rails = o.onOff("rough-rails", true);
  s.time_step_s = c.time_step_s;
  namingAsTyped([&] { s.validate(); }, {{"start_speed", o.field("from-speed")},
                                        {"target_speed", o.field("to-speed")},
                                        {"max_duration", o.field("max-duration")},
                                        {"output_rate", o.field("output-rate")},
                                        {"burst_amplitude", o.field("burst-threshold")},
                                        {"time_step", "case.time_step_s"}});
  require(s.max_duration_s * s.output_rate_hz <= kStartUpMaxSamples, o.field("max-duration"), s.max_duration_s,
          o.field("max-duration") + " x " + o.field("output-rate") + " <= " + formatValue(kStartUpMaxSamples) +
              " recorded samples (the report's size)");
  return s;
}

AnalysisReport startUp(const AnalysisCase& c, const AnalysisOptions& o) {
  const StartUpOptions opt = startUpOptions(c, o);
  const ParameterTable t = parameterTable(c);
  const WheelsetParameters w = caseWheelset(c, t);
  const DriveModel base = caseDriveBase(c, t, w);
  const SupplyMotor motor = caseSupplyMotor(c, t);
  const TractionCharacteristic demand = TractionCharacteristic::fromTable(t);
  const ControlParameters control = ControlParameters::fromTable(t);
  const TorqueHarmonics harmonics = TorqueHarmonics::fromTable(t);
  const TrainParameters train = TrainParameters::fromTable(t);
  const LoadLinesAtSpeed loads = opt.rough_rails ? caseLoadLines(c, caseVertical(c, t, w)) : LoadLinesAtSpeed{};
  const StartUpResult s = wheelset::startUp(base, motor, demand, control, harmonics, train, loads, opt);
  const StartUpHistory& h = s.history;

  ReportTable history{"start_up_history", "/history_csv", {s.method},
                      {{"time_s", h.time_s, {}},
                       {"speed_m_s", h.speed_m_s, {}},
                       {"speed_kmh", {}, {}},
                       {"distance_m", h.distance_m, {}},
                       {"supply_frequency_hz", h.supply_frequency_hz, {}},
                       {"demand_wheelset_torque_nm", h.demand_wheelset_torque_nm, {}},
                       {"torque_factor", h.torque_factor, {}},
                       {"creepage_wheel1", h.creepage1, {}},
                       {"creepage_wheel2", h.creepage2, {}},
                       {"measured_creepage", h.measured_creepage, {}},
                       {"adhesion_limit_creepage", h.adhesion_creepage, {}},
                       {"traction_force_n", h.traction_force_n, {}},
                       {"motor_torque_wheelset_nm", h.motor_torque_wheelset_nm, {}},
                       {"coupling_torque_wheelset_nm", h.coupling_torque_wheelset_nm, {}},
                       {"friction_wheel1_n", h.friction1_n, {}},
                       {"friction_wheel2_n", h.friction2_n, {}}}};
  for (double v : h.speed_m_s) history.columns[2].values.push_back(v * kKmhPerMPerS);
  ReportTable events{"start_up_events", "/events_csv", {"events of the start-up in time order"},
                     {{"time_s", {}, {}}, {"speed_kmh", {}, {}}, {"event", {}, {}}, {"duration_s", {}, {}},
                      {"frequency_hz", {}, {}}, {"amplitude_n", {}, {}}}};
  nlohmann::json event_list = nlohmann::json::array();
  std::map<std::string, int> counts;
  for (const StartUpEvent& e : s.events) {
    const double row[] = {e.time_s, e.speed_m_s * kKmhPerMPerS};
    events.columns[0].values.push_back(row[0]);
    events.columns[1].values.push_back(row[1]);
    events.columns[2].text.push_back(e.kind);
    events.columns[3].values.push_back(e.duration_s);
    events.columns[4].values.push_back(e.frequency_hz);
    events.columns[5].values.push_back(e.amplitude_n);
    ++counts[e.kind];
  }
  // The critical speeds the run passes (the Campbell diagram over its speed range, linearised) and
  // when it passes them.
  CampbellOptions co;
  co.speed_min_m_s = opt.start_speed_m_s;
  co.speed_max_m_s = std::max(opt.start_speed_m_s * (1 + 1e-6), s.outputs.final_speed_m_s);
  co.speeds = kStartUpCampbellSpeeds;
  nlohmann::json passed = nlohmann::json::array();
  if (co.speed_max_m_s > co.speed_min_m_s * (1 + 1e-3))
    for (const CampbellCrossing& x : campbellDiagram(base, motor, demand, harmonics, co).crossings)
      passed.push_back({{"order", x.order},
                        {"mode", x.mode},
                        {"speed_kmh", x.speed_m_s * kKmhPerMPerS},
                        {"time_s", timeAtSpeed(h, x.speed_m_s)},
                        {"frequency_hz", x.frequency_hz},
                        {"linearised_traction_amplitude_n", x.response.traction_amplitude_n},
                        {"linearised_coupling_amplitude_nm", x.response.coupling_amplitude_nm}});
  const StartUpOutputs& r = s.outputs;
  const auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  AnalysisReport out;
  out.summary = {
      {"case", c.toJson()},
      {"model", base.description()},
      {"method", s.method},
      {"options", {{"from_speed_m_s", opt.start_speed_m_s}, {"to_speed_m_s", opt.target_speed_m_s},
                   {"max_duration_s", opt.max_duration_s}, {"anti_slip", opt.anti_slip}, {"harmonics", opt.harmonics},
                   {"rough_rails", opt.rough_rails}}},
      {"train", {{"equivalent_mass_kg", train.equivalentMass()}, {"driven_wheelsets", train.driven_wheelsets},
                 {"gradient", train.gradient}}},
      {"traction_characteristic",
       {{"starting_torque_nm", demand.demand_ratio * demand.nominal_wheelset_torque_nm},
        {"nominal_power_w", demand.nominal_wheelset_torque_nm * demand.base_speed_m_s / base.wheelRadius()}}},
      {"control", {{"torque_ramp_time_s", control.torque_ramp_time_s},
                   {"anti_slip_creepage", control.anti_slip_creepage},
                   {"anti_slip_creepage_rate_per_s", control.anti_slip_creepage_rate_per_s},
                   {"anti_slip_min_factor", control.anti_slip_min_factor},
                   {"wheel_spin_creepage", opt.wheel_spin_creepage}}},
      {"outputs",
       {{"target_reached", r.target_reached},
        {"wheel_spin", r.wheel_spin},
        {"duration_s", r.duration_s},
        {"time_to_target_s", finite(r.time_to_target_s)},
        {"distance_m", r.distance_m},
        {"final_speed_m_s", r.final_speed_m_s},
        {"final_speed_kmh", r.final_speed_m_s * kKmhPerMPerS},
        {"mean_acceleration_m_s2", r.mean_acceleration_m_s2},
        {"traction_force_peak_n", r.traction_force_peak_n},
        {"traction_force_variation_rms_n", r.traction_force_variation_rms_n},
        {"coupling_torque_peak_nm", r.coupling_torque_peak_nm},
        {"coupling_torque_variation_rms_nm", r.coupling_torque_variation_rms_nm},
        {"creepage_peak", r.creepage_peak},
        {"descending_branch_time_s", r.descending_branch_time_s},
        {"stick_slip_bursts", r.stick_slip_bursts},
        {"stick_slip_peak_amplitude_n", r.stick_slip_peak_amplitude_n},
        {"anti_slip_interventions", r.anti_slip_interventions},
        {"anti_slip_time_s", r.anti_slip_time_s},
        {"min_torque_factor", r.min_torque_factor},
        {"energy_balance_residual", r.energy_balance_residual}}},
      {"event_counts", counts},
      {"critical_speeds_passed", passed}};
  if (r.wheel_spin)
    out.warnings.push_back("the wheels spin (mean creepage beyond " + formatValue(opt.wheel_spin_creepage) + ") at " +
                           formatValue(std::round(r.final_speed_m_s * kKmhPerMPerS * 10) / 10) +
                           " km/h: the demand exceeds the adhesion limit" +
                           (opt.anti_slip ? std::string()
                                          : " and no anti-slip control acts (" + o.field("anti-slip") + " off)"));
  out.tables.push_back(std::move(history));
  out.tables.push_back(std::move(events));
  return out;
}

}  // namespace wheelset::analyses
