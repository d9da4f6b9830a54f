// Identification (identification.hpp): free parameters -> a LeastSquaresProblem whose batch
// evaluates each point as a copy of the base case, the fit, and the result with its residual
// table, fitted case and fitted parameter file.
#include "wheelset/optimiser/identification.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>

#include "wheelset/case/case_models.hpp"
#include "wheelset/optimiser/parallel_for.hpp"
#include "wheelset/parameters/parameter_writer.hpp"
#include "wheelset/vertical/track.hpp"
#include "wheelset/vertical/track_damping_keys.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::optimiser {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Finite-difference steps (internal space): round-off optimum for closed-form and exact models
// (least_squares.hpp), and the step for a located frequency, whose location noise (~1e-6 Hz for
// kLocatedFrequencyToleranceHz) must stay small against f * step * sensitivity (~1e-2 Hz).
constexpr double kExactModelStep = 6e-6;
constexpr double kLocatedFrequencyStep = 1e-3;
// Default range of a positive free parameter about its start: a decade either way.
constexpr double kDefaultRangeFactor = 10.0;
constexpr double kMaxDampingDegree = 0.99;  // as AnalysisCase::validate for the damping degrees
constexpr double kMaxRoughnessOffsetDb = 60.0;  // as AnalysisCase::validate

// Numeric case fields that stand for a parameter-file key (the case's value overrides the key):
// a fitted value is written to that key of the fitted parameter file.
const std::map<std::string, std::string>& caseFieldKeys() {
  static const std::map<std::string, std::string> m = {
      {"crown_position_m", "axle.crown_position"},
      {"coupling_damping_degree", "drive.coupling_damping_degree"},
      {"guidance_damping_degree", "drive.guidance_damping_degree"},
      {"guidance_stiffness_n_m", "drive.guidance_stiffness"},
  };
  return m;
}

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

bool usesLocatedFrequency(const std::vector<Measurement>& data) {
  for (const Measurement& m : data)
    for (const FrequencyTarget& f : m.frequencies)
      for (const char* q : {"bogie_bounce", "bogie_roll", "wheelset_on_track", "rail_antiresonance"})
        if (f.quantity.rfind(q, 0) == 0) return true;
  return false;
}

FitParameter resolve(const AnalysisCase& base, const FreeParameter& f) {
  const std::string field = f.field + " " + f.name;
  require(f.name != "seed", field, 0.0, "a continuous parameter (the seed is an integer)");
  // A viscous coefficient acts only with viscous damping: with hysteretic damping it would be a
  // parameter no data can see.
  require(!findViscousTrackDampingKey(f.name) || base.track_damping == TrackDamping::kViscous, field, 0.0,
          "a viscous track damping key is fitted with viscous track damping (case track_damping viscous, --damping viscous)");
  FitParameter p;
  p.name = f.name;
  try {
    p.start = base.get(f.name);
  } catch (const ValidationError& e) {
    if (e.field() != f.name) throw;  // the name is neither a case field nor a key: say where it came from
    throw ValidationError(f.field, "'" + f.name + "'", "each " + f.field + " key is " + e.rule());
  }
  AnalysisCase probe = base;
  probe.set(f.name, p.start);
  const bool positive = p.start > 0;
  if (f.name == "roughness_level_offset_db") {
    p.lower = -kMaxRoughnessOffsetDb, p.upper = kMaxRoughnessOffsetDb;
  } else if (positive) {
    p.lower = p.start / kDefaultRangeFactor, p.upper = p.start * kDefaultRangeFactor;
    if (contains(f.name, "loss_factor")) p.upper = std::min(p.upper, TrackParameters::kMaxLossFactor);
    if (contains(f.name, "damping_degree") || contains(f.name, "damping_ratio")) p.upper = std::min(p.upper, kMaxDampingDegree);
  } else {
    p.lower = -kInf, p.upper = kInf;
  }
  if (f.lower) p.lower = *f.lower;
  if (f.upper) p.upper = *f.upper;
  require(p.lower < p.upper, field, p.lower, "lower bound < upper bound (" + formatValue(p.upper) + ")");
  p.log_scale = f.log_scale.value_or(p.lower > 0);
  if (p.log_scale) require(p.lower > 0 && std::isfinite(p.lower), field, p.lower, "a log-scale parameter has a finite lower bound > 0");
  require(p.start >= p.lower && p.start <= p.upper, field, p.start,
          "the start (the case's value) lies in [" + formatValue(p.lower) + ", " + formatValue(p.upper) +
              "]; move it with --set " + f.name + "=VALUE or widen the bounds");
  return p;
}

// Weighted residuals of one measurement for its predictions; rows appended when given.
void residualsOf(const Measurement& m, const std::vector<Complex>& model, std::vector<double>& r,
                 std::vector<ResidualRow>* rows) {
  const std::string label = m.kind + ":" + m.origin;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto row = [&](std::string q, double f, double v, double meas, double mod, double res) {
    if (rows) rows->push_back({label, std::move(q), f, v, meas, mod, res});
  };
  for (std::size_t i = 0; i < m.frf.size(); ++i) {
    const FrfPoint& p = m.frf[i];
    const double mag = std::abs(model[i]);
    const double res = (std::log(mag) - std::log(p.magnitude)) / p.sigma_rel;
    r.push_back(res);
    row("ln|" + m.magnitude_column + "|", p.frequency_hz, nan, p.magnitude, mag, res);
    if (m.has_phase) {
      const double phase = std::arg(model[i]);
      const double d = std::remainder(phase - p.phase_rad, 2 * std::numbers::pi);
      r.push_back(d / p.sigma_phase_rad);
      row("phase_rad", p.frequency_hz, nan, p.phase_rad, phase, d / p.sigma_phase_rad);
    }
  }
  for (std::size_t i = 0; i < m.frequencies.size(); ++i) {
    const FrequencyTarget& f = m.frequencies[i];
    const double v = model[i].real();
    r.push_back((v - f.value_hz) / f.sigma_hz);
    row(f.quantity, f.value_hz, nan, f.value_hz, v, r.back());
  }
  for (std::size_t i = 0; i < m.accelerations.size(); ++i) {
    const AccelerationTarget& a = m.accelerations[i];
    const double v = model[i].real();
    r.push_back((std::log(v) - std::log(a.rms_m_s2)) / a.sigma_rel);
    row("axle_box_wheel" + std::to_string(a.wheel) + "_rms_m_s2", nan, a.speed_m_s, a.rms_m_s2, v, r.back());
  }
  for (std::size_t i = 0; i < m.outputs.size(); ++i) {
    const OutputTarget& o = m.outputs[i];
    const double v = model[i].real();
    const std::string q = o.output + " (" + std::string(toString(o.pads)) + " pads)";
    require(v > 0, m.origin + ":" + std::to_string(o.line) + " " + q, v, "the model's output is > 0 (fitted on a log scale)");
    r.push_back((std::log(v) - std::log(o.value)) / o.sigma_rel);
    row(q, nan, nan, o.value, v, r.back());
  }
}

std::vector<double> allResiduals(const AnalysisCase& c, const std::vector<Measurement>& data,
                                 std::vector<ResidualRow>* rows = nullptr) {
  std::vector<double> r;
  for (const Measurement& m : data) residualsOf(m, predict(c, m), r, rows);
  return r;
}

std::vector<std::string> residualNames(const std::vector<Measurement>& data) {
  std::vector<std::string> names;
  for (const Measurement& m : data) {
    for (const FrfPoint& p : m.frf) {
      names.push_back(m.origin + ":" + std::to_string(p.line) + " magnitude");
      if (m.has_phase) names.push_back(m.origin + ":" + std::to_string(p.line) + " phase");
    }
    for (const FrequencyTarget& f : m.frequencies) names.push_back(m.origin + ":" + std::to_string(f.line) + " " + f.quantity);
    for (const AccelerationTarget& a : m.accelerations) names.push_back(m.origin + ":" + std::to_string(a.line) + " rms");
    for (const OutputTarget& o : m.outputs) names.push_back(m.origin + ":" + std::to_string(o.line) + " " + o.output);
  }
  return names;
}

AnalysisCase withValues(const AnalysisCase& base, const std::vector<FitParameter>& p, const std::vector<double>& x) {
  AnalysisCase c = base;
  for (std::size_t i = 0; i < p.size(); ++i) c.set(p[i].name, x[i]);
  return c;
}

}  // namespace

namespace {

std::vector<FitParameter> resolveAll(const AnalysisCase& base, const std::vector<FreeParameter>& free) {
  std::vector<FitParameter> out;
  std::set<std::string> names;
  for (const FreeParameter& f : free) {
    require(names.insert(f.name).second, f.field + " " + f.name, 0.0, "each free parameter is named once");
    out.push_back(resolve(base, f));
  }
  return out;
}

}  // namespace

void validateFreeParameters(const AnalysisCase& base, const std::vector<FreeParameter>& free) {
  (void)resolveAll(base, free);
}

void IdentificationOptions::validate() const {
  requirePositive("identification.loss_scale", loss_scale);
  resolveThreads(threads);
  require(max_iterations >= 1, "identification.max_iterations", max_iterations, "identification.max_iterations >= 1");
  if (fd_relative_step) requireInOpenRange("identification.fd_relative_step", *fd_relative_step, 0.0, 0.1);
  requirePositive("identification.default_sigma_rel", default_sigma_rel);
}

IdentificationResult identify(const AnalysisCase& base, const std::vector<Measurement>& data,
                              const std::vector<FreeParameter>& free, const IdentificationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.validate();
  base.validate();
  require(!data.empty(), "identification.measurements", 0.0, "at least one measurement");
  require(!free.empty(), "identification.free", 0.0, "at least one free parameter");
  LeastSquaresProblem problem;
  problem.parameters = resolveAll(base, free);
  for (const Measurement& m : data) problem.residual_count += m.residualCount();
  problem.residual_names = residualNames(data);
  const int threads = options.threads;
  const std::vector<FitParameter> params = problem.parameters;
  problem.evaluate = [&base, &data, params, threads](const std::vector<std::vector<double>>& points) {
    std::vector<ResidualValues> out(points.size());
    const std::vector<std::string> errors = parallelFor(points.size(), threads, [&](std::size_t k) {
      out[k].residuals = allResiduals(withValues(base, params, points[k]), data);
      out[k].ok = true;
    });
    for (std::size_t k = 0; k < points.size(); ++k)
      if (!errors[k].empty()) out[k] = ResidualValues{false, errors[k], {}};
    return out;
  };

  LeastSquaresOptions lso;
  lso.loss = options.loss;
  lso.loss_scale = options.loss_scale;
  lso.max_iterations = options.max_iterations;
  lso.fd_relative_step = options.fd_relative_step.value_or(usesLocatedFrequency(data) ? kLocatedFrequencyStep : kExactModelStep);
  lso.progress = options.progress;
  const LeastSquaresResult fit = fitLeastSquares(problem, lso);

  IdentificationResult r;
  r.status = fit.status;
  r.message = fit.message;
  r.covariance = fit.covariance;
  r.correlation = fit.correlation;
  r.residual_count = problem.residual_count;
  r.initial_cost = fit.initial_cost;
  r.cost = fit.cost;
  r.cost_history = fit.cost_history;
  r.singular_values = fit.singular_values;
  r.iterations = fit.iterations;
  r.evaluations = fit.evaluations;
  r.fitted_case = base;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const FitParameter& p = params[i];
    IdentifiedParameter ip;
    ip.name = p.name;
    ip.start = p.start, ip.lower = p.lower, ip.upper = p.upper, ip.log_scale = p.log_scale;
    if (i < fit.parameters.size()) {
      const FittedParameter& f = fit.parameters[i];
      ip.value = f.value, ip.std_dev = f.std_dev, ip.identifiable = f.identifiable, ip.at_bound = f.at_bound;
    } else {
      ip.value = p.start, ip.std_dev = std::numeric_limits<double>::quiet_NaN();
    }
    if (ip.identifiable) r.fitted_case.set(p.name, ip.value);
    r.parameters.push_back(ip);
  }
  std::string hidden;
  for (const IdentifiedParameter& ip : r.parameters)
    if (!ip.identifiable) hidden += (hidden.empty() ? "" : ", ") + ip.name;
  if (!hidden.empty())
    r.message += (r.message.empty() ? "" : "; ") + std::string("not identifiable (kept at the start in the fitted case, ") +
                 "file and residual table): " + hidden;
  r.fitted_table = parameterTable(r.fitted_case);
  for (const IdentifiedParameter& ip : r.parameters) {
    if (!ip.identifiable) continue;
    if (r.fitted_table.contains(ip.name)) {
      r.fitted_sources[ip.name] = "fit";
    } else if (const auto k = caseFieldKeys().find(ip.name); k != caseFieldKeys().end()) {
      r.fitted_table = r.fitted_table.with(k->second, ip.value);
      r.fitted_sources[k->second] = "fit";
    }
  }
  try {
    allResiduals(r.fitted_case, data, &r.residuals);
    if (r.fitted_case.track_damping == TrackDamping::kViscous) {
      for (const Measurement& m : data) {
        if (m.spec.kind != MeasurementKind::kRailReceptance) continue;
        const PadPreset pads = m.spec.pads.value_or(r.fitted_case.pads);
        const TrackParameters tp = TrackParameters::fromTable(r.fitted_table, pads, TrackDamping::kViscous);
        const std::string preset(toString(pads));
        r.derived[preset + ".pad_damping_ns_m2"] = tp.pad_damping_ns_m2;
        r.derived[preset + ".ballast_damping_ns_m2"] = tp.ballast_damping_ns_m2;
      }
    }
  } catch (const std::exception& e) {
    r.residuals.clear();
    r.message += (r.message.empty() ? "" : "; ") + std::string("the fitted case cannot be evaluated: ") + e.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace wheelset::optimiser
