// The Campbell diagram of a case's drive along its traction characteristic (MODEL.md §5b): the
// report behind `wheelset campbell` and the server's Campbell RPC.
#include <climits>
#include <cmath>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/case/result_json.hpp"
#include "wheelset/drive/campbell.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::analyses {

namespace {

constexpr double kKmhPerMPerS = 3.6;

std::string columnName(const char* mode) {
  std::string s(mode);
  for (char& ch : s)
    if (ch == ' ' || ch == '-') ch = '_';
  return s;
}

nlohmann::json crossingJson(const CampbellCrossing& x) {
  return {{"order", x.order},
          {"mode", x.mode},
          {"speed_m_s", x.speed_m_s},
          {"speed_kmh", x.speed_m_s * kKmhPerMPerS},
          {"frequency_hz", x.frequency_hz},
          {"supply_frequency_hz", x.supply_frequency_hz},
          {"damping_ratio", x.damping_ratio},
          {"adhesion_limited", x.adhesion_limited},
          {"torque_amplitude_nm", x.response.torque_amplitude_nm},
          {"traction_amplitude_n", x.response.traction_amplitude_n},
          {"coupling_amplitude_nm", x.response.coupling_amplitude_nm},
          {"friction_amplitude_n", x.response.friction_amplitude_n}};
}

}  // namespace

CampbellOptions campbellOptions(const AnalysisOptions& o) {
  CampbellOptions c;
  if (!o.has("speeds")) return c;
  const SpeedRange r = parseSpeedRange(o, "speeds");
  c.speed_min_m_s = r.min_m_s;
  c.speed_max_m_s = r.max_m_s;
  c.speeds = r.count;
  // The parts of V1:V2:N named apart, so that a rule between them reads "--speeds V2 > --speeds V1".
  namingAsTyped([&] { c.validate(); }, {{"speeds.min", o.field("speeds") + " V1"}, {"speeds.max", o.field("speeds") + " V2"},
                                        {"speeds.count", o.field("speeds") + " N"}});
  require(c.speeds <= kCampbellMaxSpeeds, o.field("speeds"), c.speeds,
          "at most " + std::to_string(kCampbellMaxSpeeds) + " speeds in " + o.field("speeds"));
  return c;
}

SpeedRange parseSpeedRange(const AnalysisOptions& o, const std::string& name) {
  const std::string field = o.field(name), text = o.text(name, "");
  const std::size_t a = text.find(':'), b = a == std::string::npos ? a : text.find(':', a + 1);
  if (a == std::string::npos || b == std::string::npos || text.find(':', b + 1) != std::string::npos)
    throw ValidationError(field, "'" + text + "'", field + " is V1:V2:N (speeds in m/s, N points)");
  SpeedRange r;
  r.min_m_s = parseNumber(text.substr(0, a), field + " V1");
  r.max_m_s = parseNumber(text.substr(a + 1, b - a - 1), field + " V2");
  // Any integer here: the range is campbellOptions' rule (parseInteger would call 1 "not an integer").
  r.count = static_cast<int>(parseInteger(text.substr(b + 1), field + " N", INT_MIN, INT_MAX));
  return r;
}

AnalysisReport campbell(const AnalysisCase& c, const AnalysisOptions& o) {
  const CampbellOptions opt = campbellOptions(o);
  const ParameterTable t = parameterTable(c);
  const DriveModel base = caseDriveBase(c, t, caseWheelset(c, t));
  const SupplyMotor motor = caseSupplyMotor(c, t);
  const TractionCharacteristic demand = TractionCharacteristic::fromTable(t);
  const TorqueHarmonics harmonics = TorqueHarmonics::fromTable(t);
  const CampbellDiagram g = campbellDiagram(base, motor, demand, harmonics, opt);

  ReportTable table{"campbell", "/csv",
                    {"Campbell diagram along the traction characteristic: damped natural frequencies of the drive "
                     "linearised about the controlled regime at each speed, and the converter's harmonic orders 6 f1, 12 f1 "
                     "with the linearised response to them"},
                    {{"speed_m_s", {}, {}}, {"speed_kmh", {}, {}}, {"supply_frequency_hz", {}, {}},
                     {"slip_frequency_hz", {}, {}}, {"supply_voltage_v", {}, {}}, {"wheelset_torque_nm", {}, {}},
                     {"creepage", {}, {}}, {"adhesion_limited", {}, {}}}};
  for (int m = 0; m < kCampbellModes; ++m) table.columns.push_back({columnName(kCampbellModeNames[m]) + "_hz", {}, {}});
  for (int m = 0; m < kCampbellModes; ++m)
    table.columns.push_back({columnName(kCampbellModeNames[m]) + "_damping_ratio", {}, {}});
  for (int k = 0; k < kHarmonicOrders; ++k) {
    const std::string order = "order" + std::to_string(kHarmonicOrder[k]);
    table.columns.push_back({order + "_hz", {}, {}});
    table.columns.push_back({order + "_traction_amplitude_n", {}, {}});
    table.columns.push_back({order + "_coupling_amplitude_nm", {}, {}});
  }
  for (const CampbellPoint& p : g.points) {
    std::vector<double> row = {p.speed_m_s, p.speed_m_s * kKmhPerMPerS, p.supply_frequency_hz, p.slip_frequency_hz,
                               p.supply_voltage_v, p.demand_wheelset_torque_nm, p.creepage, p.adhesion_limited ? 1.0 : 0.0};
    row.insert(row.end(), p.mode_hz.begin(), p.mode_hz.end());
    row.insert(row.end(), p.damping_ratio.begin(), p.damping_ratio.end());
    for (const HarmonicResponse& h : p.harmonic)
      row.insert(row.end(), {h.frequency_hz, h.traction_amplitude_n, h.coupling_amplitude_nm});
    for (std::size_t col = 0; col < row.size(); ++col) table.columns[col].values.push_back(row[col]);
  }
  ReportTable crossings{"campbell_crossings", "/crossings_csv",
                        {"critical speeds: a drive mode's frequency equals a harmonic order k f1, located by bisection in V"},
                        {{"order", {}, {}}, {"mode", {}, {}}, {"speed_m_s", {}, {}}, {"speed_kmh", {}, {}},
                         {"frequency_hz", {}, {}}, {"supply_frequency_hz", {}, {}}, {"damping_ratio", {}, {}},
                         {"adhesion_limited", {}, {}}, {"torque_amplitude_nm", {}, {}}, {"traction_amplitude_n", {}, {}},
                         {"coupling_amplitude_nm", {}, {}}, {"friction_amplitude_n", {}, {}}}};
  nlohmann::json list = nlohmann::json::array();
  for (const CampbellCrossing& x : g.crossings) {
    list.push_back(crossingJson(x));
    crossings.columns[1].text.push_back(x.mode);
    const double row[] = {static_cast<double>(x.order), x.speed_m_s, x.speed_m_s * kKmhPerMPerS, x.frequency_hz,
                          x.supply_frequency_hz, x.damping_ratio, x.adhesion_limited ? 1.0 : 0.0,
                          x.response.torque_amplitude_nm, x.response.traction_amplitude_n, x.response.coupling_amplitude_nm,
                          x.response.friction_amplitude_n};
    crossings.columns[0].values.push_back(row[0]);
    for (std::size_t col = 1; col < std::size(row); ++col) crossings.columns[col + 1].values.push_back(row[col]);
  }
  int limited = 0;
  for (const CampbellPoint& p : g.points) limited += p.adhesion_limited ? 1 : 0;
  AnalysisReport r;
  r.summary = {{"case", c.toJson()},
               {"model", base.description()},
               {"speeds", {{"min_m_s", opt.speed_min_m_s}, {"max_m_s", opt.speed_max_m_s}, {"count", opt.speeds}}},
               {"traction_characteristic",
                {{"starting_torque_nm", demand.demand_ratio * demand.nominal_wheelset_torque_nm},
                 {"nominal_power_w", demand.nominal_wheelset_torque_nm * demand.base_speed_m_s / base.wheelRadius()},
                 {"base_speed_m_s", demand.base_speed_m_s}}},
               {"supply", {{"pole_pairs", motor.polePairs()},
                           {"nominal_supply_frequency_hz", motor.nominalSupplyFrequency()},
                           {"base_frequency_hz", motor.supply().base_frequency_hz}}},
               {"harmonics", {{"order6_amplitude", harmonics.order6_amplitude}, {"order12_amplitude", harmonics.order12_amplitude}}},
               {"adhesion_limited_points", limited},
               {"crossings", list},
               {"peak", {{"traction_amplitude_n", g.peak_traction_amplitude_n},
                         {"speed_m_s", g.peak_speed_m_s},
                         {"speed_kmh", g.peak_speed_m_s * kKmhPerMPerS},
                         {"order", g.peak_order}}}};
  if (limited > 0)
    r.warnings.push_back(std::to_string(limited) + " of " + std::to_string(g.points.size()) +
                         " speeds demand more than the adhesion limit: there the regime is held just below it "
                         "(adhesion_limited = 1), as an anti-slip control would");
  r.tables.push_back(std::move(table));
  r.tables.push_back(std::move(crossings));
  return r;
}

}  // namespace wheelset::analyses
