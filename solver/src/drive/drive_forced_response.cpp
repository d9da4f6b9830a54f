#include "wheelset/drive/drive_forced_response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "wheelset/drive/campbell.hpp"
#include "wheelset/drive/torque_response.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/integrators.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {

void ForcedResponseOptions::validate() const {
  requirePositive("forced.time_step", time_step_s);
  require(time_step_s <= kMaxTimeStep_s, "forced.time_step", time_step_s, "forced.time_step <= 2.5e-4 s (4 steps per period of a 1000 Hz load line)");
  requireNonNegative("forced.transient", transient_s);
  requirePositive("forced.record", record_s);
  requireNonNegative("forced.load_scale", load_scale);
  if (harmonics) {
    harmonics->validate();
    requirePositive("forced.supply_frequency", supply_frequency_hz);
    // The highest order present on the step's grid as the load lines are: 4 steps per period.
    const int order = harmonics->order12_amplitude > 0 ? 12 : 6;
    const double limit_hz = 1.0 / (4.0 * kMaxTimeStep_s) / order;
    require(supply_frequency_hz <= limit_hz, "forced.supply_frequency", supply_frequency_hz,
            "forced.supply_frequency <= " + formatValue(limit_hz) + " Hz (its " + std::to_string(order) +
                "th harmonic at most 1000 Hz: 4 steps per period)");
  }
}

namespace {

// Whole periods of a line spectrum with spacing df (the lines are multiples of df).
double wholePeriods(double t, double df) {
  const double period = 1.0 / df;
  return std::ceil(t / period - 1e-9) * period;
}

double lineSpacing(const VerticalSpectra& s) {
  require(s.frequency_hz.size() >= 2, "loads.lines", static_cast<double>(s.frequency_hz.size()), "at least two load lines");
  const double df = s.frequency_hz[1] - s.frequency_hz[0];
  require(std::abs(s.frequency_hz[0] - df) <= 1e-9 * df, "loads.frequency_hz[0]", s.frequency_hz[0],
          "load lines at n df, n = 1, 2, ... (whole periods of the record)");
  return df;
}

}  // namespace

ForcedResponseSize forcedResponseSize(const ForcedResponseOptions& o, double df) {
  ForcedResponseSize z;
  z.transient_s = wholePeriods(o.transient_s, df);
  z.record_s = wholePeriods(o.record_s, df);
  const double period = 1.0 / df;
  z.step_s = period / std::ceil(period / o.time_step_s - 1e-9);
  z.steps = std::lround((z.transient_s + z.record_s) / z.step_s);
  z.recorded_steps = z.steps - std::lround(z.transient_s / z.step_s);
  z.load_samples = static_cast<std::size_t>(std::lround(2.0 * period / z.step_s));
  return z;
}

ForcedResponse forcedResponse(const DriveModel& m, const StationaryRegime& r, const VerticalSpectra& loads,
                              const ForcedResponseOptions& o) {
  o.validate();
  const double df = lineSpacing(loads);
  ForcedResponse out;
  // The step is rounded down to a whole number of steps per load period 1/df, so that the
  // loads' period, the transient and the record are whole numbers of steps.
  const ForcedResponseSize size = forcedResponseSize(o, df);
  out.transient_s = size.transient_s;
  out.record_s = size.record_s;
  const double period = 1.0 / df;
  const double h = size.step_s, q0 = m.staticLoad();
  out.sample_rate_hz = 1.0 / h;
  // Loads on the RK4 stage times t, t + h/2, t + h: sampled at 2/h. They repeat every load
  // period 1/df (the lines are multiples of df), so one period is synthesised and read
  // cyclically; per sample, the creep force's load terms (Q^(2/3) and the rest) are computed
  // once here instead of in every right-hand side.
  const TimeGrid grid{2.0 / h, period};
  const ContactForceSeries q = contactForceSeries(loads, q0, grid);
  const std::size_t samples = q.wheel1_n.size();
  std::vector<double> load[2] = {std::vector<double>(samples), std::vector<double>(samples)};
  std::vector<PolachCreepModel::LoadTerms> terms[2] = {std::vector<PolachCreepModel::LoadTerms>(samples),
                                                       std::vector<PolachCreepModel::LoadTerms>(samples)};
  for (int j = 0; j < 2; ++j) {
    const std::vector<double>& series = j == 0 ? q.wheel1_n : q.wheel2_n;
    for (std::size_t k = 0; k < samples; ++k) {
      load[j][k] = q0 + o.load_scale * (series[k] - q0);
      terms[j][k] = m.creep().loadTerms(load[j][k]);
    }
  }
  // Sample of time t on the stage grid (t = n h / 2), wrapped into the period.
  auto sample = [&](double t) { return static_cast<std::size_t>(std::lround(t * grid.sample_rate_hz)) % samples; };
  using State = DriveModel::State<double>;
  const long steps = size.steps;
  const long first_recorded = steps - size.recorded_steps;
  for (int c = 0; c < kDriveOutputs; ++c) {
    out.channels[c].name = kDriveOutputNames[c];
    out.channels[c].unit = kDriveOutputUnits[c];
    out.channels[c].series.reserve(static_cast<std::size_t>(steps - first_recorded));
  }
  // The integration with the motor torque's factor at time t (1 without harmonics: the
  // characteristic exactly, the same values as before the option existed).
  const auto integrate = [&](const auto& torque_factor) {
    const auto f = [&](double t, const State& y) {
      const std::size_t k = sample(t);
      return m.derivative(y, terms[0][k], terms[1][k], nullptr, torque_factor(t));
    };
    State y = r.state;
    DriveModel::Outputs<double> z{};
    // First same as last: the evaluation at a step's end gives both its outputs and the next
    // step's first stage.
    State k1 = m.derivative(y, terms[0][0], terms[1][0], &z, torque_factor(0.0));
    for (long k = 0; k < steps; ++k) {
      if (k % kCancellationStride == 0) checkCancelled("the time-domain forced response");
      const double t = k * h;
      y = rk4StepFromSlope(f, t, y, k1, h);
      const std::size_t end = sample((k + 1) * h);
      k1 = m.derivative(y, terms[0][end], terms[1][end], &z, torque_factor((k + 1) * h));
      if (k + 1 > first_recorded) {
        const double v[kDriveOutputs] = {z.traction_force_n, z.motor_torque_wheelset, z.friction1_n, z.friction2_n,
                                         z.coupling_torque_wheelset};
        for (int c = 0; c < kDriveOutputs; ++c) out.channels[c].series.push_back(v[c]);
      }
    }
  };
  if (o.harmonics) {
    const TorqueHarmonics harmonics = *o.harmonics;
    const double omega1 = 2.0 * std::numbers::pi * o.supply_frequency_hz;  // the supply's phase rate
    integrate([&](double t) { return harmonics.factor(omega1 * t); });
  } else {
    integrate([](double) { return 1.0; });
  }
  // Contact over the record (the loads at the step ends, as the outputs see them).
  // Counted in place: a copy of the record per wheel would cost more than the count.
  for (int j = 0; j < 2; ++j) {
    ContactLoss& l = out.contact_loss[j];
    l.min_load_n = std::numeric_limits<double>::infinity();
    long lost = 0;
    for (long k = first_recorded + 1; k <= steps; ++k) {
      const double qk = load[j][sample(k * h)];
      l.min_load_n = std::min(l.min_load_n, qk);
      lost += qk <= 0.0 ? 1 : 0;
    }
    l.fraction = static_cast<double>(lost) / static_cast<double>(steps - first_recorded);
  }
  for (auto& c : out.channels) {
    c.mean = mean(c.series);
    c.rms = rmsVariation(c.series);
    requireFiniteResult(c.name, c.rms, "RMS of the time-domain response (RK4, fixed step " + formatValue(h) + " s)");
    if (!o.spectra) continue;
    checkCancelled("the time-domain spectra");
    c.spectrum = amplitudeSpectrum(c.series, out.sample_rate_hz);  // one FFT plan for every channel (cached)
  }
  std::ostringstream d;
  d << "time domain, nonlinear: RK4 with fixed step " << h << " s, loads synthesised at " << grid.sample_rate_hz
    << " Hz (one load period, read cyclically), transient " << out.transient_s << " s discarded, record " << out.record_s << " s; load scale "
    << o.load_scale;
  if (o.harmonics)
    d << "; converter torque harmonics on the fixed supply f1 = " << o.supply_frequency_hz << " Hz: C_m [1 + "
      << o.harmonics->order6_amplitude << " cos(2 pi 6 f1 t) + " << o.harmonics->order12_amplitude << " cos(2 pi 12 f1 t)]";
  out.method = d.str();
  return out;
}

LinearForcedResponse linearForcedResponse(const DriveFrequencyResponse& h, const VerticalSpectra& loads, double scale,
                                          bool keep_lines) {
  requireNonNegative("forced.load_scale", scale);
  LinearForcedResponse out;
  out.method = "frequency domain, linearised about the stationary regime; load scale " + formatValue(scale);
  const auto& dq1 = loads.at(VerticalOutput::kContactForce, 0);
  const auto& dq2 = loads.at(VerticalOutput::kContactForce, 1);
  if (keep_lines) {
    out.frequency_hz = loads.frequency_hz;
    for (auto& l : out.lines) l.resize(loads.frequency_hz.size());
  }
  std::array<double, kDriveOutputs> sum{};
  std::array<Complex*, kDriveOutputs> lines{};
  if (keep_lines)
    for (int c = 0; c < kDriveOutputs; ++c) lines[c] = out.lines[c].data();
  h.responseLines(loads.frequency_hz.data(), dq1.data(), dq2.data(), loads.frequency_hz.size(), scale, sum, lines);
  for (int c = 0; c < kDriveOutputs; ++c) {
    out.rms[c] = std::sqrt(0.5 * sum[c]);
    requireFiniteResult(kDriveOutputNames[c], out.rms[c], "RMS of the linearised response");
  }
  out.loads_rms = out.rms;
  out.regime_max_real_part = h.maxRealPart();
  return out;
}

double fixedSupplyFrequency(const DriveModel& m, int pole_pairs) {
  if (m.usesEquivalentCircuit()) return m.motorCircuit()->supply_frequency_hz;
  require(pole_pairs >= 1, "motor.pole_pairs", pole_pairs, "motor.pole_pairs >= 1");
  return pole_pairs * m.synchronousSpeed() / (2.0 * std::numbers::pi);
}

std::vector<TorqueHarmonicLine> torqueHarmonicLines(const DriveModel& m, const StationaryRegime& r,
                                                    const TorqueHarmonics& h, double f1) {
  h.validate();
  requirePositive("forced.supply_frequency", f1);
  const TorqueFrequencyResponse response(m, linearise(m, r));
  const double mean_shaft_torque = r.motor_torque_nm / m.gearRatio();
  const double amplitude[kHarmonicOrders] = {h.order6_amplitude, h.order12_amplitude};
  std::vector<TorqueHarmonicLine> lines;
  for (int k = 0; k < kHarmonicOrders; ++k) {
    TorqueHarmonicLine l;
    l.order = kHarmonicOrder[k];
    l.frequency_hz = l.order * f1;
    l.torque_amplitude_nm = amplitude[k] * mean_shaft_torque;
    const auto z = response(l.frequency_hz);
    for (int c = 0; c < kDriveOutputs; ++c) l.response[c] = z[c] * l.torque_amplitude_nm;
    lines.push_back(l);
  }
  return lines;
}

void addTorqueHarmonics(LinearForcedResponse& r, std::vector<TorqueHarmonicLine> lines) {
  for (int c = 0; c < kDriveOutputs; ++c) {
    double sum = r.loads_rms[c] * r.loads_rms[c];
    for (const TorqueHarmonicLine& l : lines) sum += 0.5 * std::norm(l.response[c]);
    r.rms[c] = std::sqrt(sum);
    requireFiniteResult(kDriveOutputNames[c], r.rms[c], "RMS of the linearised response with the torque harmonics");
  }
  r.method += "; with the converter torque harmonics";
  for (const TorqueHarmonicLine& l : lines)
    r.method += ", " + std::to_string(l.order) + " f1 = " + formatValue(l.frequency_hz) + " Hz";
  r.method += " (separate lines, incoherent with the loads')";
  r.harmonics = std::move(lines);
}

LinearForcedResponse linearForcedResponse(const DriveModel& m, const StationaryRegime& r, const VerticalSpectra& loads,
                                          double scale, bool keep_lines) {
  return linearForcedResponse(DriveFrequencyResponse(linearise(m, r)), loads, scale, keep_lines);
}

}  // namespace wheelset
