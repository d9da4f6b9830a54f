#include "wheelset/case/analyses.hpp"

#include <cstdio>
#include <map>
#include <optional>

#include "analyses_internal.hpp"
#include "wheelset/numerics/frequency_grid.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

namespace {

struct KindInfo {
  AnalysisKind kind;
  const char* name;
  AnalysisReport (*run)(const AnalysisCase&, const AnalysisOptions&);
  std::set<std::string> options;
};

const std::vector<KindInfo>& kinds() {
  static const std::vector<KindInfo> k = {
      {AnalysisKind::kModes, "modes", analyses::modes, {"modes", "axle-boxes"}},
      {AnalysisKind::kReceptance, "receptance", analyses::receptance,
       {"model", "method", "modes", "fmin", "fmax", "points", "loss-factor", "axle-boxes"}},
      {AnalysisKind::kTrack, "track", analyses::track, {"fmin", "fmax", "points"}},
      {AnalysisKind::kFrf, "frf", analyses::frf, {"fmin", "fmax", "points"}},
      {AnalysisKind::kSpectra, "spectra", analyses::spectra, {}},
      {AnalysisKind::kForces, "forces", analyses::forces, {"duration", "sample-rate"}},
      {AnalysisKind::kCreep, "creep", analyses::creep, {}},
      {AnalysisKind::kStationary, "stationary", analyses::stationary, {}},
      {AnalysisKind::kStability, "stability", analyses::stability, {}},
      {AnalysisKind::kForced, "forced", analyses::forced, {"method", "history", "harmonics"}},
      {AnalysisKind::kFreeMotion, "free-motion", analyses::freeMotion, {"duration", "perturbation"}},
      {AnalysisKind::kParameters, "params", analyses::parameters, {}},
      {AnalysisKind::kMotor, "motor", analyses::motor, {"supply-frequency", "points"}},
      {AnalysisKind::kCampbell, "campbell", analyses::campbell, {"speeds"}},
      {AnalysisKind::kStartUp, "start-up", analyses::startUp,
       {"from-speed", "to-speed", "max-duration", "output-rate", "burst-threshold", "anti-slip", "harmonics", "rough-rails"}},
      {AnalysisKind::kBifurcation, "bifurcation", analyses::bifurcation,
       {"parameter", "from", "to", "second", "second-range", "perturbation", "points", "segments", "steps-per-period"}},
  };
  return k;
}

const KindInfo& kindInfo(AnalysisKind k) {
  for (const auto& i : kinds())
    if (i.kind == k) return i;
  throw ValidationError("analysis", std::to_string(static_cast<int>(k)), "a known analysis");
}

}  // namespace

std::string_view toString(AnalysisKind k) { return kindInfo(k).name; }

AnalysisKind parseAnalysisKind(std::string_view name, std::string_view field) {
  std::string list;
  for (const auto& i : kinds()) {
    if (name == i.name) return i.kind;
    list += (list.empty() ? "" : ", ") + std::string(i.name);
  }
  throw ValidationError(std::string(field), "'" + std::string(name) + "'", std::string(field) + " is one of " + list);
}

const std::set<std::string>& analysisOptionNames(AnalysisKind k) { return kindInfo(k).options; }

AnalysisReport runAnalysis(AnalysisKind k, const AnalysisCase& c, const AnalysisOptions& options) {
  const KindInfo& info = kindInfo(k);
  options.requireKnown(info.options);
  c.validate();
  AnalysisReport r = info.run(c, options);
  r.analysis = info.name;
  return r;
}

bool isLongAnalysis(AnalysisKind k, const AnalysisOptions& options) {
  return k == AnalysisKind::kFreeMotion || k == AnalysisKind::kStartUp || k == AnalysisKind::kBifurcation ||
         (k == AnalysisKind::kForced && options.text("method", "both") != "linear");
}

namespace analyses {

FrequencyGrid gridFromOptions(const AnalysisOptions& o, GridDefaults d) {
  const int points = o.integer("points", d.points);
  require(points >= 2 && points <= 1000000, o.field("points"), points, "2 <= " + o.field("points") + " <= 1000000");
  const double fmin = o.number("fmin", d.fmin_hz), fmax = o.number("fmax", d.fmax_hz);
  std::optional<FrequencyGrid> grid;  // the grid's own rules, named by the options
  namingAsTyped([&] { grid.emplace(FrequencyGrid::linear(fmin, fmax, points)); },
                {{"f_min", o.field("fmin")}, {"f_max", o.field("fmax")}});
  return std::move(*grid);
}

// Below one part in a million of the time (a Gaussian estimate's far tail) loss of contact is
// not worth a warning.
constexpr double kContactLossWarningFraction = 1e-6;

void warnContactLoss(AnalysisReport& r, const std::string& what, double fraction1, double fraction2) {
  if (fraction1 <= kContactLossWarningFraction && fraction2 <= kContactLossWarningFraction) return;
  char text[400];
  std::snprintf(text, sizeof text,
                "%s: wheel-rail contact lost (Q <= 0) %.3g %% / %.3g %% of the time on wheel 1 / 2; the linear "
                "vertical model assumes permanent contact, so these loads are beyond its validity",
                what.c_str(), 100 * fraction1, 100 * fraction2);
  r.warnings.push_back(text);
}

}  // namespace analyses

}  // namespace wheelset
