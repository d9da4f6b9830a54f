#include "start_up_events.hpp"

#include <algorithm>
#include <cmath>

namespace wheelset {

namespace {

constexpr double kSpeedBin_m_s = 0.25;  // the adhesion-limit creepage varies by < 1 % over it

// Least-squares line through y[a, b) against the index; returns the residuals' half range and
// the number of sign changes of the residuals.
struct WindowShape {
  double amplitude = 0;
  int zero_crossings = 0;
  double mean = 0;
};

WindowShape windowShape(const std::vector<double>& y, std::size_t a, std::size_t b) {
  const double n = static_cast<double>(b - a);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = a; k < b; ++k) {
    const double x = static_cast<double>(k - a);
    sx += x;
    sy += y[k];
    sxx += x * x;
    sxy += x * y[k];
  }
  const double den = n * sxx - sx * sx;
  const double slope = den != 0 ? (n * sxy - sx * sy) / den : 0.0, offset = (sy - slope * sx) / n;
  WindowShape w;
  w.mean = sy / n;
  double lo = 0, hi = 0, last = 0;
  for (std::size_t k = a; k < b; ++k) {
    const double r = y[k] - (offset + slope * static_cast<double>(k - a));
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    if (k > a && (r > 0) != (last > 0)) ++w.zero_crossings;
    last = r;
  }
  w.amplitude = 0.5 * (hi - lo);
  return w;
}

double variationRms(const std::vector<double>& y, std::size_t half) {
  if (y.empty()) return 0.0;
  std::vector<double> prefix(y.size() + 1, 0.0);
  for (std::size_t k = 0; k < y.size(); ++k) prefix[k + 1] = prefix[k] + y[k];
  double sum = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const std::size_t a = k > half ? k - half : 0, b = std::min(y.size(), k + half + 1);
    const double d = y[k] - (prefix[b] - prefix[a]) / static_cast<double>(b - a);
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(y.size()));
}

}  // namespace

double StartUpEvents::adhesionCreepage(const DriveModel& m, double speed_m_s) {
  const auto at = [&](long bin) {
    auto it = adhesion_.find(bin);
    if (it != adhesion_.end()) return it->second;
    const double v = std::max(DriveParameters::kMinRunningSpeed_m_s, bin * kSpeedBin_m_s);
    const auto adh = m.creep().adhesionLimit(v, m.staticLoad());
    return adhesion_[bin] = adh.creepage;
  };
  const double x = speed_m_s / kSpeedBin_m_s;
  const long bin = static_cast<long>(std::floor(x));
  const double w = x - static_cast<double>(bin);
  return (1 - w) * at(bin) + w * at(bin + 1);
}

void StartUpEvents::finish(const StartUpHistory& h, bool anti_slip, const std::string& stop,
                           std::vector<StartUpEvent>& events) {
  const std::size_t n = h.time_s.size();
  if (n < 2) return;
  const double dt = h.time_s[1] - h.time_s[0];
  const std::size_t window = std::max<std::size_t>(4, static_cast<std::size_t>(std::lround(kWindow_s / dt)));
  std::vector<StartUpEvent> found;
  // Branch and stick-slip, window by window.
  bool descending = false;
  bool in_burst = false;
  StartUpEvent burst;
  int burst_crossings = 0;
  double burst_span_s = 0;
  std::vector<double> mean_creepage(n);
  for (std::size_t k = 0; k < n; ++k) mean_creepage[k] = 0.5 * (h.creepage1[k] + h.creepage2[k]);
  const auto close_burst = [&] {
    if (!in_burst) return;
    burst.frequency_hz = burst_span_s > 0 ? 0.5 * burst_crossings / burst_span_s : 0.0;
    found.push_back(burst);
    ++bursts_;
    burst_peak_n_ = std::max(burst_peak_n_, burst.amplitude_n);
    in_burst = false;
  };
  for (std::size_t a = 0; a + window <= n; a += window) {
    const std::size_t b = a + window;
    const WindowShape s = windowShape(mean_creepage, a, b);
    double adh = 0;
    for (std::size_t k = a; k < b; ++k) adh += h.adhesion_creepage[k];
    adh /= static_cast<double>(window);
    const bool now_descending = s.mean > adh;
    if (now_descending != descending)
      found.push_back({h.time_s[a], h.speed_m_s[a], now_descending ? "descending-branch" : "ascending-branch", 0, 0, 0});
    descending = now_descending;
    if (descending) descending_s_ += static_cast<double>(window) * dt;
    const WindowShape tr = windowShape(h.traction_force_n, a, b);
    if (descending && tr.amplitude > burst_amplitude_n_) {
      if (!in_burst) {
        in_burst = true;
        burst = {h.time_s[a], h.speed_m_s[a], "stick-slip", 0, 0, 0};
        burst_crossings = 0;
        burst_span_s = 0;
      }
      burst.duration_s = h.time_s[b - 1] + dt - burst.time_s;
      burst.amplitude_n = std::max(burst.amplitude_n, tr.amplitude);
      burst_crossings += tr.zero_crossings;
      burst_span_s += static_cast<double>(window) * dt;
    } else {
      close_burst();
    }
  }
  close_burst();
  // Anti-slip interventions: the torque factor below 1.
  if (anti_slip) {
    constexpr double kFullFactor = 1.0 - 1e-9;  // the factor is clamped at exactly 1 when recovered
    bool acting = false;
    StartUpEvent act;
    for (std::size_t k = 0; k < n; ++k) {
      const bool now = h.torque_factor[k] < kFullFactor;
      if (now && !acting) act = {h.time_s[k], h.speed_m_s[k], "anti-slip", 0, 0, 0};
      if (!now && acting) {
        act.duration_s = h.time_s[k] - act.time_s;
        anti_slip_s_ += act.duration_s;
        found.push_back(act);
        found.push_back({h.time_s[k], h.speed_m_s[k], "anti-slip-end", 0, 0, 0});
        ++interventions_;
      }
      acting = now;
    }
    if (acting) {
      act.duration_s = h.time_s[n - 1] - act.time_s;
      anti_slip_s_ += act.duration_s;
      found.push_back(act);
      ++interventions_;
    }
  }
  found.push_back({h.time_s[n - 1], h.speed_m_s[n - 1], stop, 0, 0, 0});
  std::stable_sort(found.begin(), found.end(), [](const StartUpEvent& x, const StartUpEvent& y) { return x.time_s < y.time_s; });
  events.insert(events.end(), found.begin(), found.end());
}

StartUpOutputs StartUpEvents::outputs(const StartUpHistory& h) const {
  StartUpOutputs r;
  const std::size_t n = h.time_s.size();
  if (n == 0) return r;
  const double dt = n > 1 ? h.time_s[1] - h.time_s[0] : 1.0;
  const std::size_t half = static_cast<std::size_t>(std::lround(0.5 * kMovingMean_s / dt));
  for (std::size_t k = 0; k < n; ++k) {
    r.traction_force_peak_n = std::max(r.traction_force_peak_n, h.traction_force_n[k]);
    r.coupling_torque_peak_nm = std::max(r.coupling_torque_peak_nm, std::abs(h.coupling_torque_wheelset_nm[k]));
    r.creepage_peak = std::max(r.creepage_peak, 0.5 * (h.creepage1[k] + h.creepage2[k]));
    r.min_torque_factor = std::min(r.min_torque_factor, h.torque_factor[k]);
  }
  r.traction_force_variation_rms_n = variationRms(h.traction_force_n, half);
  r.coupling_torque_variation_rms_nm = variationRms(h.coupling_torque_wheelset_nm, half);
  r.descending_branch_time_s = descending_s_;
  r.stick_slip_bursts = bursts_;
  r.stick_slip_peak_amplitude_n = burst_peak_n_;
  r.anti_slip_interventions = interventions_;
  r.anti_slip_time_s = anti_slip_s_;
  return r;
}

}  // namespace wheelset
