// The analyses of the drive on a converter (MODEL.md §5b): the motor's torque-speed family over
// supply frequencies (the thesis's §6.2 Fig. 47, measured on a converter-fed stand).
#include <cmath>
#include <iterator>
#include <numbers>
#include <sstream>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::analyses {

namespace {

using std::numbers::pi;

constexpr double kRpmPerRadPerS = 60.0 / (2.0 * pi);
constexpr double kKmhPerMPerS = 3.6;

}  // namespace

MotorFamilyOptions motorFamilyOptions(const AnalysisOptions& o) {
  MotorFamilyOptions m;
  m.points = o.integer("points", kMotorDefaultPoints);
  require(m.points >= kMotorMinPoints && m.points <= kMotorMaxPoints, o.field("points"), m.points,
          std::to_string(kMotorMinPoints) + " <= " + o.field("points") + " <= " + std::to_string(kMotorMaxPoints));
  if (!o.has("supply-frequency")) return m;
  const std::string field = o.field("supply-frequency");
  const std::string list = o.text("supply-frequency", "");
  std::istringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    const std::string at = indexedField(field, m.supply_frequencies_hz.size());
    const double f = parseNumber(item, at);
    require(f > 0 && f <= kMotorMaxSupplyFrequency_hz, at, f,
            "0 < " + field + " <= " + formatValue(kMotorMaxSupplyFrequency_hz) + " Hz, each");
    m.supply_frequencies_hz.push_back(f);
  }
  const double count = static_cast<double>(m.supply_frequencies_hz.size());
  if (m.supply_frequencies_hz.empty() || (!list.empty() && list.back() == ','))
    throw ValidationError(field, "'" + list + "'", field + " is a comma-separated list of supply frequencies in Hz");
  require(count <= kMotorMaxSupplyFrequencies, field, count,
          "at most " + std::to_string(kMotorMaxSupplyFrequencies) + " supply frequencies in " + field);
  return m;
}

AnalysisReport motor(const AnalysisCase& c, const AnalysisOptions& o) {
  MotorFamilyOptions opt = motorFamilyOptions(o);
  const ParameterTable t = parameterTable(c);
  const SupplyMotor m = caseSupplyMotor(c, t);
  const MotorParameters mp = MotorParameters::fromTable(t);
  const double fn = m.nominalSupplyFrequency();
  if (opt.supply_frequencies_hz.empty()) {
    opt.supply_frequencies_hz.assign(std::begin(kFig47SupplyFrequencies_hz), std::end(kFig47SupplyFrequencies_hz));
    opt.supply_frequencies_hz.push_back(fn);
  }
  const int p = m.polePairs();
  const double i = mp.gear_ratio, radius = mp.reference_wheel_radius_m;
  const auto trainKmh = [&](double rotor_rad_s) { return rotor_rad_s * radius / i * kKmhPerMPerS; };

  ReportTable table{"motor_torque_speed", "/csv",
                    {"torque-speed family of the converter-fed motor (MODEL.md 5b): one curve per supply frequency "
                     "f1 at U1 of the V/f law, from standstill to the generating side at slip -s_k",
                     "train_speed_kmh at ideal rolling on new wheels (V = Omega R_ref / i); torque_wheelset_nm = i "
                     "torque_motor_nm (rigid gear, no losses)"},
                    {{"supply_frequency_hz", {}, {}},
                     {"supply_voltage_v", {}, {}},
                     {"rotor_speed_rad_s", {}, {}},
                     {"rotor_speed_rpm", {}, {}},
                     {"train_speed_kmh", {}, {}},
                     {"slip", {}, {}},
                     {"torque_motor_nm", {}, {}},
                     {"torque_wheelset_nm", {}, {}}}};
  nlohmann::json curves = nlohmann::json::array();
  for (double f1 : opt.supply_frequencies_hz) {
    const double u1 = m.voltage(f1), sync = 2 * pi * f1 / p;
    const SupplyMotor::Breakdown b = m.breakdown(f1, u1);
    // To the generating side as far as the motoring breakdown lies below synchronism (slip -s_k):
    // every curve shows the same stretch of its characteristic around synchronism.
    const double top = (1.0 + b.slip) * sync;
    for (int k = 0; k < opt.points; ++k) {
      const double w = top * k / (opt.points - 1);
      const double torque = m.torque(w, f1, u1);
      const double row[] = {f1, u1, w, w * kRpmPerRadPerS, trainKmh(w), 1.0 - w / sync, torque, i * torque};
      for (std::size_t col = 0; col < std::size(row); ++col) table.columns[col].values.push_back(row[col]);
    }
    curves.push_back({{"supply_frequency_hz", f1},
                      {"supply_voltage_v", u1},
                      {"synchronous_speed_rad_s", sync},
                      {"synchronous_speed_rpm", sync * kRpmPerRadPerS},
                      {"synchronous_train_speed_kmh", trainKmh(sync)},
                      {"breakdown",
                       {{"torque_motor_nm", b.torque_nm},
                        {"torque_wheelset_nm", i * b.torque_nm},
                        {"slip", b.slip},
                        {"slip_frequency_hz", b.slip_frequency_hz},
                        {"rotor_speed_rad_s", b.rotor_speed_rad_s},
                        {"rotor_speed_rpm", b.rotor_speed_rad_s * kRpmPerRadPerS},
                        {"train_speed_kmh", trainKmh(b.rotor_speed_rad_s)}}}});
  }
  const SupplyParameters& s = m.supply();
  AnalysisReport r;
  r.tables.push_back(std::move(table));
  r.summary = {
      {"case", c.toJson()},
      {"figure",
       "thesis §6.2 Fig. 47: motor torque against speed at supply frequencies 25, 45, 48 and 50 Hz on a "
       "converter-fed stand; the stand's motor is not the locomotive's, so the shapes compare, not the values"},
      {"supply_law",
       {{"law", "U1 = U_b (b + (1 - b) f1 / f_b) below the base frequency f_b, U_b above (field weakening)"},
        {"pole_pairs", p},
        {"base_frequency_hz", s.base_frequency_hz},
        {"base_phase_voltage_v", s.base_phase_voltage_v},
        {"voltage_boost", s.voltage_boost},
        {"stator_resistance_ratio", s.stator_resistance_ratio},
        {"stator_resistance_ohm", m.statorResistance()},
        {"rotor_resistance_ohm", m.rotorResistance()},
        {"leakage_inductance_h", m.leakageInductance()},
        {"nominal_supply_frequency_hz", fn},
        {"nominal_phase_voltage_v", m.voltage(fn)}}},
      {"gear_ratio", i},
      {"reference_wheel_radius_m", radius},
      {"nominal_wheelset_torque_nm", mp.nominal_wheelset_torque_nm},
      {"points_per_curve", opt.points},
      {"curves", std::move(curves)}};
  return r;
}

}  // namespace wheelset::analyses
