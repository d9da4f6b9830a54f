// Measurement files of the identification (identification.hpp): kinds, free-parameter syntax
// and the strict CSV parser. Every error names file:line, the column and the rule.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/optimiser/identification.hpp"
#include "wheelset/numerics/csv_text.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(trimCsvCell(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A finite number in a cell, else ValidationError "<where> <column>".
double cellNumber(const std::string& where, const std::string& column, const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size())
    throw ValidationError(where + " " + column, "'" + cell + "'", column + " is a number");
  if (!std::isfinite(v)) throw ValidationError(where + " " + column, "'" + cell + "'", column + " is finite");
  return v;
}

void requireCell(bool ok, const std::string& where, const std::string& column, double v, const std::string& rule) {
  if (!ok) throw ValidationError(where + " " + column, formatValue(v), rule);
}

struct MagnitudeColumn {
  const char* name;
  FrfQuantity quantity;
  bool torsion;
};
const std::vector<MagnitudeColumn>& magnitudeColumns() {
  static const std::vector<MagnitudeColumn> t = {
      {"receptance_m_per_n", FrfQuantity::kReceptance, false},
      {"mobility_m_per_n_s", FrfQuantity::kMobility, false},
      {"accelerance_m_per_n_s2", FrfQuantity::kAccelerance, false},
      {"receptance_rad_per_n_m", FrfQuantity::kReceptance, true},
      {"mobility_rad_per_n_m_s", FrfQuantity::kMobility, true},
      {"accelerance_rad_per_n_m_s2", FrfQuantity::kAccelerance, true},
  };
  return t;
}

}  // namespace

const std::vector<std::string>& measurementKindNames() {
  static const std::vector<std::string> names = {
      "rail",         "rail-elastic",       "rail-rigid",         "torsion-wheel1",      "torsion-wheel2",
      "torsion-crown", "bending-sym-wheel1", "bending-sym-wheel2", "bending-anti-wheel1", "bending-anti-wheel2",
      "frequencies",  "axle-box",           "outputs"};
  return names;
}

MeasurementSpec parseMeasurementKind(const std::string& kind, const std::string& field) {
  MeasurementSpec s;
  if (kind == "rail") return s;
  if (kind == "rail-elastic" || kind == "rail-rigid") {
    s.pads = kind == "rail-elastic" ? PadPreset::kElastic : PadPreset::kRigid;
    return s;
  }
  if (kind.rfind("torsion-", 0) == 0) {
    s.kind = MeasurementKind::kTorsionReceptance;
    s.probe = kind.substr(8);
    if (s.probe == "wheel1" || s.probe == "wheel2" || s.probe == "crown") return s;
  } else if (kind.rfind("bending-sym-", 0) == 0 || kind.rfind("bending-anti-", 0) == 0) {
    s.kind = MeasurementKind::kBendingReceptance;
    s.antisymmetric = kind.rfind("bending-anti-", 0) == 0;
    s.probe = kind.substr(s.antisymmetric ? 13 : 12);
    if (s.probe == "wheel1" || s.probe == "wheel2") return s;
  } else if (kind == "frequencies") {
    s.kind = MeasurementKind::kNaturalFrequencies;
    return s;
  } else if (kind == "axle-box") {
    s.kind = MeasurementKind::kAxleBoxAcceleration;
    return s;
  } else if (kind == "outputs") {
    s.kind = MeasurementKind::kCaseOutputs;
    return s;
  }
  throw ValidationError(field, "'" + kind + "'", "the kind is one of " + joined(measurementKindNames()));
}

const std::vector<std::string>& naturalFrequencyQuantities() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out = {"torsion_1", "torsion_2", "bending_1", "bending_2", "bending_axle_boxes_1",
                                    "bending_axle_boxes_2"};
    for (const char* suffix : {"", "_elastic", "_rigid"})
      for (const char* q : {"bogie_bounce", "bogie_roll", "wheelset_on_track", "rail_antiresonance",
                            "sleeper_antiresonance", "rail_cut_on_lower", "rail_cut_on_upper"})
        out.push_back(std::string(q) + suffix);
    return out;
  }();
  return names;
}

std::size_t Measurement::residualCount() const {
  return frf.size() * (has_phase ? 2 : 1) + frequencies.size() + accelerations.size() + outputs.size();
}

FreeParameter parseFreeParameter(const std::string& text, const std::string& field) {
  FreeParameter p;
  p.field = field;
  const auto eq = text.find('=');
  p.name = trimCsvCell(text.substr(0, eq));
  if (p.name.empty()) throw ValidationError(field, "'" + text + "'", field + " is KEY or KEY=LO:HI");
  if (eq == std::string::npos) return p;
  const std::string range = text.substr(eq + 1);
  const auto colon = range.find(':');
  if (colon == std::string::npos || range.find(':', colon + 1) != std::string::npos)
    throw ValidationError(field, "'" + text + "'", field + " is KEY or KEY=LO:HI");
  const std::string lo = trimCsvCell(range.substr(0, colon)), hi = trimCsvCell(range.substr(colon + 1));
  if (!lo.empty()) p.lower = cellNumber(field, p.name + " lower bound", lo);
  if (!hi.empty()) p.upper = cellNumber(field, p.name + " upper bound", hi);
  if (p.lower && p.upper && !(*p.lower < *p.upper))
    throw ValidationError(field + " " + p.name, "'" + range + "'", "LO < HI");
  return p;
}

Measurement parseMeasurement(std::string_view text, const std::string& kind, const std::string& origin,
                             double default_sigma_rel) {
  requirePositive("identification.default_sigma_rel", default_sigma_rel);
  Measurement m;
  m.kind = kind;
  m.spec = parseMeasurementKind(kind, "measurement " + origin);
  m.origin = origin;
  const bool frf = m.spec.kind == MeasurementKind::kRailReceptance || m.spec.kind == MeasurementKind::kTorsionReceptance ||
                   m.spec.kind == MeasurementKind::kBendingReceptance;
  const bool torsion = m.spec.kind == MeasurementKind::kTorsionReceptance;

  std::istringstream in{std::string(text)};
  std::vector<std::string> header;
  std::map<std::string, std::size_t> col;
  std::set<std::string> quantities_seen;
  std::set<std::pair<std::string, PadPreset>> outputs_seen;
  int line_no = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++line_no;
    const std::string line = trimCsvCell(raw);
    const std::string where = origin + ":" + std::to_string(line_no);
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (header.empty()) {
        if (!m.description.empty()) m.description += '\n';
        m.description += trimCsvCell(line.substr(1));
      }
      continue;
    }
    const std::vector<std::string> cells = splitCells(line);
    if (header.empty()) {
      header = cells;
      std::vector<std::string> allowed;
      if (frf) {
        allowed = {"frequency_hz", "phase_rad", "sigma_rel", "sigma_phase_rad"};
        for (const auto& c : magnitudeColumns())
          if (c.torsion == torsion) allowed.push_back(c.name);
      } else if (m.spec.kind == MeasurementKind::kNaturalFrequencies) {
        allowed = {"quantity", "value_hz", "sigma_hz"};
      } else if (m.spec.kind == MeasurementKind::kCaseOutputs) {
        allowed = {"output", "pads", "value", "sigma_rel"};
      } else {
        allowed = {"speed_m_s", "wheel", "acceleration_rms_m_s2", "sigma_rel"};
      }
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string column_where = where + " header column " + std::to_string(i + 1);
        if (std::find(allowed.begin(), allowed.end(), cells[i]) == allowed.end())
          throw ValidationError(column_where, "'" + cells[i] + "'",
                                "a column of a " + kind + " file is one of " + joined(allowed));
        if (col.count(cells[i])) throw ValidationError(column_where, "'" + cells[i] + "'", "each column appears once");
        col[cells[i]] = i;
      }
      auto requireColumn = [&](const std::string& name, const std::string& what) {
        if (!col.count(name))
          throw ValidationError(where + " header", "'" + line + "'", "a " + kind + " file has a column " + what);
      };
      if (frf) {
        requireColumn("frequency_hz", "frequency_hz");
        if (col["frequency_hz"] != 0)
          throw ValidationError(where + " header column 1", "'" + cells[0] + "'", "the first column is frequency_hz");
        for (const auto& c : magnitudeColumns()) {
          if (c.torsion != torsion || !col.count(c.name)) continue;
          if (!m.magnitude_column.empty())
            throw ValidationError(where + " header", "'" + line + "'", "one magnitude column only");
          m.magnitude_column = c.name;
          m.quantity = c.quantity;
        }
        if (m.magnitude_column.empty()) {
          std::vector<std::string> mags;
          for (const auto& c : magnitudeColumns())
            if (c.torsion == torsion) mags.push_back(c.name);
          requireColumn("?", "of magnitude: " + joined(mags));
        }
        m.has_phase = col.count("phase_rad") != 0;
        if (col.count("sigma_phase_rad") && !m.has_phase)
          throw ValidationError(where + " header", "'" + line + "'", "sigma_phase_rad needs a phase_rad column");
      } else if (m.spec.kind == MeasurementKind::kNaturalFrequencies) {
        for (const char* c : {"quantity", "value_hz", "sigma_hz"}) requireColumn(c, c);
      } else if (m.spec.kind == MeasurementKind::kCaseOutputs) {
        for (const char* c : {"output", "pads", "value"}) requireColumn(c, c);
      } else {
        for (const char* c : {"speed_m_s", "wheel", "acceleration_rms_m_s2"}) requireColumn(c, c);
      }
      continue;
    }
    if (cells.size() != header.size())
      throw ValidationError(where, "'" + line + "'",
                            "a row has " + std::to_string(header.size()) + " cells, like the header");
    auto number = [&](const std::string& column) { return cellNumber(where, column, cells[col.at(column)]); };
    if (frf) {
      FrfPoint p;
      p.line = line_no;
      p.frequency_hz = number("frequency_hz");
      requireCell(p.frequency_hz > 0, where, "frequency_hz", p.frequency_hz, "frequency_hz > 0");
      if (!m.frf.empty())
        requireCell(p.frequency_hz > m.frf.back().frequency_hz, where, "frequency_hz", p.frequency_hz,
                    "frequency_hz increases strictly from row to row (previous " +
                        formatValue(m.frf.back().frequency_hz) + ")");
      p.magnitude = number(m.magnitude_column);
      requireCell(p.magnitude > 0, where, m.magnitude_column, p.magnitude,
                  m.magnitude_column + " > 0 (a magnitude, fitted on a log scale)");
      if (m.has_phase) {
        p.phase_rad = number("phase_rad");
        requireCell(std::abs(p.phase_rad) <= 4 * std::acos(-1.0), where, "phase_rad", p.phase_rad,
                    "|phase_rad| <= 4 pi");
      }
      p.sigma_rel = col.count("sigma_rel") ? number("sigma_rel") : default_sigma_rel;
      requireCell(p.sigma_rel > 0, where, "sigma_rel", p.sigma_rel, "sigma_rel > 0");
      p.sigma_phase_rad = col.count("sigma_phase_rad") ? number("sigma_phase_rad") : p.sigma_rel;
      requireCell(p.sigma_phase_rad > 0, where, "sigma_phase_rad", p.sigma_phase_rad, "sigma_phase_rad > 0");
      m.frf.push_back(p);
    } else if (m.spec.kind == MeasurementKind::kNaturalFrequencies) {
      FrequencyTarget f;
      f.line = line_no;
      f.quantity = cells[col.at("quantity")];
      const auto& known = naturalFrequencyQuantities();
      if (std::find(known.begin(), known.end(), f.quantity) == known.end())
        throw ValidationError(where + " quantity", "'" + f.quantity + "'", "quantity is one of " + joined(known));
      if (!quantities_seen.insert(f.quantity).second)
        throw ValidationError(where + " quantity", "'" + f.quantity + "'", "each quantity appears once");
      f.value_hz = number("value_hz");
      requireCell(f.value_hz > 0, where, "value_hz", f.value_hz, "value_hz > 0");
      f.sigma_hz = number("sigma_hz");
      requireCell(f.sigma_hz > 0, where, "sigma_hz", f.sigma_hz, "sigma_hz > 0");
      m.frequencies.push_back(f);
    } else if (m.spec.kind == MeasurementKind::kCaseOutputs) {
      OutputTarget o;
      o.line = line_no;
      o.output = cells[col.at("output")];
      parseCaseOutput(o.output, where + " output");  // ValidationError listing the names
      o.pads = parsePadPreset(cells[col.at("pads")], where + " pads");
      if (!outputs_seen.insert({o.output, o.pads}).second)
        throw ValidationError(where + " output", "'" + o.output + "'", "each output appears once per pads preset");
      o.value = number("value");
      requireCell(o.value > 0, where, "value", o.value, "value > 0 (fitted on a log scale)");
      o.sigma_rel = col.count("sigma_rel") ? number("sigma_rel") : default_sigma_rel;
      requireCell(o.sigma_rel > 0, where, "sigma_rel", o.sigma_rel, "sigma_rel > 0");
      m.outputs.push_back(o);
    } else {
      AccelerationTarget a;
      a.line = line_no;
      a.speed_m_s = number("speed_m_s");
      requireCell(a.speed_m_s > 0, where, "speed_m_s", a.speed_m_s, "speed_m_s > 0");
      const double wheel = number("wheel");
      requireCell(wheel == 1 || wheel == 2, where, "wheel", wheel, "wheel is 1 or 2");
      a.wheel = static_cast<int>(wheel);
      a.rms_m_s2 = number("acceleration_rms_m_s2");
      requireCell(a.rms_m_s2 > 0, where, "acceleration_rms_m_s2", a.rms_m_s2, "acceleration_rms_m_s2 > 0");
      a.sigma_rel = col.count("sigma_rel") ? number("sigma_rel") : default_sigma_rel;
      requireCell(a.sigma_rel > 0, where, "sigma_rel", a.sigma_rel, "sigma_rel > 0");
      m.accelerations.push_back(a);
    }
  }
  if (header.empty()) throw ValidationError(origin, "(no header)", "a measurement file has a header line");
  if (m.residualCount() == 0) throw ValidationError(origin, "(no rows)", "a measurement file has at least one row");
  return m;
}


}  // namespace wheelset::optimiser
