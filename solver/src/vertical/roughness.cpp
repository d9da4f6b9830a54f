#include "wheelset/vertical/roughness.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <random>

#include "wheelset/numerics/validation.hpp"

namespace wheelset {

extern const char* const kEmbeddedRoughnessCsv;  // generated at build time from the data file

using std::numbers::pi;

// ---------------------------------------------------------------- RoughnessSpectrum

void RoughnessSpectrum::validate() const {
  require(!wavelength_m.empty(), "roughness.wavelength", 0.0, "roughness spectrum has at least one band");
  require(wavelength_m.size() == level_db.size(), "roughness.level", static_cast<double>(level_db.size()),
          "roughness.level has as many entries as roughness.wavelength (" +
              std::to_string(wavelength_m.size()) + ")");
  for (std::size_t i = 0; i < wavelength_m.size(); ++i) {
    requirePositive(indexedField("roughness.wavelength", i), wavelength_m[i]);
    requireFinite(indexedField("roughness.level", i), level_db[i]);
  }
  if (wavelength_m.size() >= 2) {
    const bool decreasing = wavelength_m[1] < wavelength_m[0];
    for (std::size_t i = 1; i < wavelength_m.size(); ++i) {
      const bool ok = decreasing ? wavelength_m[i] < wavelength_m[i - 1] : wavelength_m[i] > wavelength_m[i - 1];
      require(ok, indexedField("roughness.wavelength", i), wavelength_m[i],
              std::string("roughness.wavelength strictly ") + (decreasing ? "decreasing" : "increasing") +
                  " (previous " + formatValue(wavelength_m[i - 1]) + ")");
    }
  }
}

double RoughnessSpectrum::bandRms(std::size_t i) const { return 1e-6 * std::pow(10.0, level_db.at(i) / 20.0); }

namespace {

std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view cell = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
    cells.push_back(cell);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

double parseCell(std::string_view cell, const std::string& field) {
  double v = 0.0;
  const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (res.ec != std::errc() || res.ptr != cell.data() + cell.size()) {
    throw ValidationError(field, "'" + std::string(cell) + "'", "cell is a number");
  }
  requireFinite(field, v);
  return v;
}

}  // namespace

RoughnessSpectrum RoughnessSpectrum::parseCsv(std::string_view text, const std::string& column,
                                              const std::string& origin) {
  RoughnessSpectrum s;
  s.provenance = column + " from " + origin;
  std::vector<std::string_view> header;
  std::size_t col = 0;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = text.find('\n', pos);
    std::string_view line = text.substr(pos, eol == std::string_view::npos ? std::string_view::npos : eol - pos);
    pos = eol == std::string_view::npos ? text.size() + 1 : eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = origin + ":" + std::to_string(line_no);
    const std::vector<std::string_view> cells = splitCells(line);
    if (header.empty()) {
      header = cells;
      if (header[0] != "wavelength_mm") {
        throw ValidationError(where + " header", "'" + std::string(header[0]) + "'",
                              "first column is wavelength_mm");
      }
      const auto it = std::find(header.begin() + 1, header.end(), column);
      if (it == header.end()) {
        throw ValidationError(where + " " + column, "(missing)", "column " + column + " is in the header");
      }
      col = static_cast<std::size_t>(it - header.begin());
      continue;
    }
    require(cells.size() == header.size(), where + " " + column, static_cast<double>(cells.size()),
            "row has " + std::to_string(header.size()) + " cells like the header");
    if (cells[col].empty()) continue;
    const double wl_mm = parseCell(cells[0], where + " wavelength_mm");
    const double level = parseCell(cells[col], where + " " + column);
    s.wavelength_m.push_back(wl_mm * 1e-3);
    s.level_db.push_back(level);
  }
  if (header.empty()) throw ValidationError(origin + " header", "(missing)", "the file has a header line");
  s.validate();
  return s;
}

RoughnessSpectrum RoughnessSpectrum::reference(const std::string& column) {
  return parseCsv(kEmbeddedRoughnessCsv, column, "solver/data/roughness.csv (embedded)");
}

// ---------------------------------------------------------------- ERRI B176

void ErriB176Psd::validate() const {
  requirePositive("erri.a_v", a_v_m_rad);
  requirePositive("erri.omega_c", omega_c_rad_m);
  requirePositive("erri.omega_r", omega_r_rad_m);
  requirePositive("erri.min_wavelength", min_wavelength_m);
  requirePositive("erri.max_wavelength", max_wavelength_m);
  require(max_wavelength_m > min_wavelength_m, "erri.max_wavelength", max_wavelength_m,
          "erri.max_wavelength > erri.min_wavelength (= " + formatValue(min_wavelength_m) + ")");
}

double ErriB176Psd::psd(double w) const {
  const double w2 = w * w;
  return a_v_m_rad * omega_c_rad_m * omega_c_rad_m /
         ((w2 + omega_r_rad_m * omega_r_rad_m) * (w2 + omega_c_rad_m * omega_c_rad_m));
}

// ---------------------------------------------------------------- line grid

void LineGrid::validate() const {
  requirePositive("lines.df", df_hz);
  requirePositive("lines.f_max", f_max_hz);
  require(f_max_hz >= df_hz, "lines.f_max", f_max_hz,
          "lines.f_max >= lines.df (= " + formatValue(df_hz) + ")");
  require(f_max_hz / df_hz <= kMaxLines, "lines.df", df_hz,
          "lines.f_max / lines.df <= " + formatValue(kMaxLines) + " lines");
}

std::size_t LineGrid::size() const {
  validate();
  return static_cast<std::size_t>(std::floor(f_max_hz / df_hz + 1e-9));
}

std::vector<double> LineGrid::frequencies() const {
  const std::size_t n = size();
  std::vector<double> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = static_cast<double>(i + 1) * df_hz;
  return f;
}

double RoughnessLines::variance() const {
  double v = 0.0;
  for (double a : amplitude_m) v += 0.5 * a * a;
  return v;
}

namespace {
RoughnessLines emptyLines(double speed, const LineGrid& grid, std::string provenance) {
  requirePositive("speed", speed);
  RoughnessLines l;
  l.frequency_hz = grid.frequencies();
  l.amplitude_m.assign(l.frequency_hz.size(), 0.0);
  l.speed_m_s = speed;
  l.df_hz = grid.df_hz;
  l.provenance = std::move(provenance);
  return l;
}
}  // namespace

RoughnessLines bandLines(const RoughnessSpectrum& s, double speed_m_s, const LineGrid& grid,
                         double max_wavelength_m) {
  s.validate();
  require(max_wavelength_m > 0.0 && !std::isnan(max_wavelength_m), "roughness.max_wavelength",
          max_wavelength_m, "roughness.max_wavelength > 0");
  RoughnessLines l = emptyLines(speed_m_s, grid, "1/3-octave bands " + s.provenance);
  // Bands by increasing wavelength, with edges (see header).
  const std::size_t nb = s.wavelength_m.size();
  std::vector<std::size_t> order(nb);
  for (std::size_t i = 0; i < nb; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.wavelength_m[a] < s.wavelength_m[b]; });
  const double half = std::pow(2.0, 1.0 / 6.0);
  const double adjacent = std::sqrt(2.0);
  for (std::size_t j = 0; j < nb; ++j) {
    const double lc = s.wavelength_m[order[j]];
    double lo = lc / half, hi = lc * half;  // wavelength edges, m
    if (j > 0) {
      const double prev = s.wavelength_m[order[j - 1]];
      if (lc / prev < adjacent) lo = std::sqrt(lc * prev);
    }
    if (j + 1 < nb) {
      const double next = s.wavelength_m[order[j + 1]];
      if (next / lc < adjacent) hi = std::sqrt(lc * next);
    }
    const double f_lo = speed_m_s / hi, f_hi = speed_m_s / lo;
    const double r = s.bandRms(order[j]);
    const double psd = r * r / (f_hi - f_lo);  // one-sided, m^2/Hz
    const double a = std::sqrt(2.0 * psd * grid.df_hz);
    for (std::size_t n = 0; n < l.frequency_hz.size(); ++n) {
      const double f = l.frequency_hz[n];
      if (f >= f_lo && f < f_hi && speed_m_s / f <= max_wavelength_m) l.amplitude_m[n] = a;
    }
  }
  return l;
}

RoughnessLines psdLines(const ErriB176Psd& psd, double speed_m_s, const LineGrid& grid,
                        double min_exclusive_wavelength_m) {
  psd.validate();
  requireNonNegative("erri.min_exclusive_wavelength", min_exclusive_wavelength_m);
  RoughnessLines l = emptyLines(speed_m_s, grid, "ERRI B176 PSD");
  const double domega_df = 2.0 * pi / speed_m_s;  // rad/m per Hz
  for (std::size_t n = 0; n < l.frequency_hz.size(); ++n) {
    const double f = l.frequency_hz[n];
    const double lambda = speed_m_s / f;
    if (lambda <= min_exclusive_wavelength_m || lambda < psd.min_wavelength_m || lambda > psd.max_wavelength_m) continue;
    const double s_f = psd.psd(f * domega_df) * domega_df;  // m^2/Hz
    l.amplitude_m[n] = std::sqrt(2.0 * s_f * grid.df_hz);
  }
  return l;
}

void RoughnessExcitation::validate() const {
  bands.validate();
  long_waves.validate();
  requirePositive("roughness.seam_wavelength", seam_wavelength_m);
}

RoughnessExcitation RoughnessExcitation::reference() {
  RoughnessExcitation e;
  e.bands = RoughnessSpectrum::reference("CNOSSOS_M_dB");
  e.long_waves = ErriB176Psd{};
  e.seam_wavelength_m = 2.0;
  return e;
}

RoughnessExcitation::SpeedRange RoughnessExcitation::validSpeedRange() const {
  validate();
  // Shortest wavelength the bands cover: the short-wave edge of the shortest band.
  const double shortest = *std::min_element(bands.wavelength_m.begin(), bands.wavelength_m.end());
  const double edge = std::pow(2.0, -1.0 / 6.0) * shortest;
  return SpeedRange{edge * kHighestVerticalFrequency_hz, long_waves.max_wavelength_m * kLowestVerticalFrequency_hz};
}

void RoughnessExcitation::requireSpeedInRange(double speed_m_s, std::string_view field) const {
  const SpeedRange r = validSpeedRange();
  requireFinite(field, speed_m_s);
  require(speed_m_s >= r.min_m_s && speed_m_s <= r.max_m_s, field, speed_m_s,
          formatValue(r.min_m_s) + " m/s <= " + std::string(field) + " <= " + formatValue(r.max_m_s) +
              " m/s (the roughness table's wavelengths cover " + formatValue(kLowestVerticalFrequency_hz) + " .. " +
              formatValue(kHighestVerticalFrequency_hz) + " Hz at this speed)");
}

RoughnessLines roughnessLines(const RoughnessExcitation& e, double speed_m_s, const LineGrid& grid) {
  e.validate();
  e.requireSpeedInRange(speed_m_s);
  RoughnessLines l = bandLines(e.bands, speed_m_s, grid, e.seam_wavelength_m);
  const RoughnessLines p = psdLines(e.long_waves, speed_m_s, grid, e.seam_wavelength_m);
  for (std::size_t n = 0; n < l.amplitude_m.size(); ++n) {
    // Disjoint by construction (lambda <= seam vs lambda > seam): at most one is non-zero.
    l.amplitude_m[n] += p.amplitude_m[n];
  }
  l.provenance = l.provenance + " for wavelength <= " + formatValue(e.seam_wavelength_m) +
                 " m; ERRI B176 PSD (A_v " + formatValue(e.long_waves.a_v_m_rad) + " m rad) for " +
                 formatValue(e.seam_wavelength_m) + " m < wavelength <= " +
                 formatValue(e.long_waves.max_wavelength_m) + " m";
  return l;
}

// ---------------------------------------------------------------- phases

double phaseFromBits(std::uint64_t bits) {
  constexpr double kTwoPow53 = 9007199254740992.0;
  const double u = static_cast<double>(bits >> 11) / kTwoPow53;  // exact, in [0, 1)
  return -pi + 2.0 * pi * u;
}

RailPhases drawPhases(std::size_t n_lines, const PhaseOptions& options) {
  std::mt19937_64 gen(options.seed);
  RailPhases p;
  p.rail1_rad.resize(n_lines);
  for (double& v : p.rail1_rad) v = phaseFromBits(gen());
  if (options.equal_on_both_rails) {
    p.rail2_rad = p.rail1_rad;
  } else {
    p.rail2_rad.resize(n_lines);
    for (double& v : p.rail2_rad) v = phaseFromBits(gen());
  }
  return p;
}

}  // namespace wheelset
