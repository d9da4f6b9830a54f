// The free wheelset's analyses: natural frequencies and receptance tables.
#include <complex>

#include "analyses_internal.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/case/result_json.hpp"
#include "wheelset/numerics/validation.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/wheelset/torsion_model.hpp"

namespace wheelset::analyses {

namespace {

double deviationPercent(double value, double reference) { return 100.0 * (value - reference) / reference; }

nlohmann::json modeJson(int index, const ChainMode& m, nlohmann::json extra) {
  nlohmann::json j = {{"index", index}, {"kind", m.rigid ? "rigid" : "elastic"}, {"frequency_hz", m.frequencyHz()}};
  j.update(extra);
  return j;
}

// Amplitude and phase columns of a receptance table, named <name>_amplitude_<unit>, <name>_phase_rad.
ReportTable receptanceTable(const std::string& name, const ReceptanceTable& t, const std::string& unit) {
  ReportTable r{name, "/csv", {t.method}, {{"frequency_hz", t.frequency_hz, {}}}};
  for (std::size_t c = 0; c < t.names.size(); ++c) {
    ReportColumn amp{t.names[c] + "_amplitude_" + unit, {}, {}}, ph{t.names[c] + "_phase_rad", {}, {}};
    for (const auto& v : t.columns[c]) {
      amp.values.push_back(std::abs(v));
      ph.values.push_back(std::arg(v));
    }
    r.columns.push_back(std::move(amp));
    r.columns.push_back(std::move(ph));
  }
  return r;
}

nlohmann::json receptanceJson(const ReportTable& t, const std::string& method, const std::string& unit) {
  nlohmann::json j = {{"method", method}, {"unit", unit}, {"frequency_hz", t.columns[0].values}};
  for (std::size_t c = 1; c + 1 < t.columns.size(); c += 2) {
    const std::string& n = t.columns[c].name;
    j["columns"][n.substr(0, n.find("_amplitude_"))] = {{"amplitude", t.columns[c].values},
                                                         {"phase_rad", t.columns[c + 1].values}};
  }
  return j;
}

}  // namespace

AnalysisReport modes(const AnalysisCase& c, const AnalysisOptions& o) {
  const ParameterTable t = parameterTable(c);
  const WheelsetParameters p = caseWheelset(c, t);
  const int n = o.integer("modes", 2);
  require(n >= 1 && n <= 20, o.field("modes"), n, "1 <= " + o.field("modes") + " <= 20");
  const bool axle_boxes = o.flag("axle-boxes");
  const TorsionModel torsion(p);
  const auto tm = torsion.modes(n);
  const BendingModel bending(p, axle_boxes);
  const auto bm = bending.modes(n);
  // The published figures are for new wheels with the thesis's crown position.
  const WheelsetParameters ref = WheelsetParameters::fromTable(t);
  const bool comparable = p.wear == WearState::kNew && p.crown_position_m == ref.crown_position_m;
  const double torsion_pub[] = {published::kTorsionFirstHz, published::kTorsionSecondHz};
  const double bending_pub[] = {published::kBendingSymmetricHz, published::kBendingAntisymmetricHz};

  AnalysisReport r;
  nlohmann::json& j = r.summary;
  j = {{"case", c.toJson()}, {"wheelset", wheelsetJson(p, t)}, {"method", "exact (dynamic stiffness, Wittrick-Williams)"}};
  j["torsion"]["modes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < tm.size(); ++i) {
    nlohmann::json extra = {{"shape_rad", {{"wheel1", torsion.chain().modeState(tm[i], p.wheel1Position())[0]},
                                           {"wheel2", torsion.chain().modeState(tm[i], p.wheel2Position())[0]},
                                           {"crown", torsion.chain().modeState(tm[i], p.crown_position_m)[0]}}}};
    if (comparable && i >= 1 && i <= 2) {
      extra["published_hz"] = torsion_pub[i - 1];
      extra["deviation_percent"] = deviationPercent(tm[i].frequencyHz(), torsion_pub[i - 1]);
    }
    j["torsion"]["modes"].push_back(modeJson(static_cast<int>(i), tm[i], extra));
  }
  j["bending"]["axle_boxes"] = axle_boxes;
  j["bending"]["modes"] = nlohmann::json::array();
  for (std::size_t i = 0; i < bm.size(); ++i) {
    nlohmann::json extra = {{"symmetry_index", bending.symmetryIndex(bm[i])}};
    if (comparable && i >= 2 && i <= 3) {
      extra["published_hz"] = bending_pub[i - 2];
      extra["deviation_percent"] = deviationPercent(bm[i].frequencyHz(), bending_pub[i - 2]);
    }
    j["bending"]["modes"].push_back(modeJson(static_cast<int>(i), bm[i], extra));
  }
  return r;
}

AnalysisReport receptance(const AnalysisCase& c, const AnalysisOptions& o) {
  const ParameterTable t = parameterTable(c);
  const WheelsetParameters p = caseWheelset(c, t);
  const std::string model = o.text("model", "torsion");
  const std::string method = o.text("method", "modal");
  if (model != "torsion" && model != "bending")
    throw ValidationError(o.field("model"), "'" + model + "'", o.field("model") + " is torsion or bending");
  if (method != "modal" && method != "exact")
    throw ValidationError(o.field("method"), "'" + method + "'", o.field("method") + " is modal or exact");
  if (method == "exact" && o.has("modes"))
    throw ValidationError(o.field("modes"), o.text("modes", ""), "applies to method modal (exact uses all modes)");
  if (method == "modal" && o.has("loss-factor"))
    throw ValidationError(o.field("loss-factor"), o.text("loss-factor", ""), "applies to method exact (modal uses zeta_t)");
  const int n = o.integer("modes", 2);
  require(n >= 0 && n <= 50, o.field("modes"), n, "0 <= " + o.field("modes") + " <= 50");
  const FrequencyGrid grid = gridFromOptions(o, kReceptanceGrid);
  namingAsTyped([&] { requireAxleFrequencyRange(grid); }, {{"frequency_grid.max", o.field("fmax")}});
  // Hysteretic loss factor equal to the viscous modal damping at resonance: eta = 2 zeta.
  const double eta = o.number("loss-factor", 2.0 * p.modal_damping_ratio);

  ReceptanceTable table;
  std::string unit;
  if (model == "torsion") {
    const TorsionModel m(p);
    unit = "rad_per_Nm";
    table = method == "modal" ? m.modalReceptance(grid, n, m.standardProbes())
                              : m.exactReceptance(grid, eta, m.standardProbes());
  } else {
    const BendingModel m(p, o.flag("axle-boxes"));
    unit = "m_per_N";
    const auto run = [&](const std::vector<PointLoad>& loads) {
      return method == "modal" ? m.modalReceptance(grid, n, loads, m.wheelProbes())
                               : m.exactReceptance(grid, eta, loads, m.wheelProbes());
    };
    const ReceptanceTable sym = run(m.symmetricLoad()), anti = run(m.antisymmetricLoad());
    table = sym;
    table.method = sym.method + "; columns sym_*: Q1 = Q2 = 1 N, anti_*: Q1 = -Q2 = 1 N";
    table.names.clear();
    table.columns.clear();
    for (std::size_t k = 0; k < sym.names.size(); ++k) {
      table.names.push_back("sym_" + sym.names[k]);
      table.columns.push_back(sym.columns[k]);
    }
    for (std::size_t k = 0; k < anti.names.size(); ++k) {
      table.names.push_back("anti_" + anti.names[k]);
      table.columns.push_back(anti.columns[k]);
    }
  }
  AnalysisReport r;
  r.tables.push_back(receptanceTable("receptance_" + model, table, unit));
  r.summary = {{"case", c.toJson()}, {"wheelset", wheelsetJson(p, t)}, {"model", model},
               {"receptance", receptanceJson(r.tables[0], table.method, unit)}};
  return r;
}

}  // namespace wheelset::analyses
