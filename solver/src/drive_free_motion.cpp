#include "wheelset/drive_free_motion.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "wheelset/signal_analysis.hpp"
#include "wheelset/validation.hpp"

namespace wheelset {

namespace {

// Half peak-to-peak amplitude of x over samples [begin, end).
double amplitude(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  if (end <= begin + 1) return 0.0;
  const auto [lo, hi] = std::minmax_element(x.begin() + static_cast<long>(begin), x.begin() + static_cast<long>(end));
  return 0.5 * (*hi - *lo);
}

std::vector<double> slice(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  return std::vector<double>(x.begin() + static_cast<long>(begin), x.begin() + static_cast<long>(end));
}

}  // namespace

FreeMotionResult freeMotion(const DriveModel& m, const StationaryRegime& r, const FreeMotionOptions& o) {
  requirePositive("free_motion.duration", o.duration_s);
  requireFinite("free_motion.perturbation", o.perturbation);
  requirePositive("free_motion.output_rate", o.output_rate_hz);
  using State = DriveModel::State<double>;
  const double q0 = m.staticLoad();
  const auto f = [&](double, const State& y) { return m.derivative<double>(y, q0, q0); };
  State y0 = r.state;
  for (int k : {DriveModel::kRebound, DriveModel::kQ1, DriveModel::kQ2}) y0[k] *= 1.0 + o.perturbation;
  const double twist0 = m.wheelTwist(r.state);
  const double traction0 = m.outputs<double>(r.state, q0, q0).traction_force_n;

  FreeMotionResult out;
  std::ostringstream desc;
  desc << "Dormand-Prince 5(4), rtol " << o.integrator.relative_tolerance << ", atol " << o.integrator.absolute_tolerance
       << ", max step " << o.integrator.max_step_s << " s; cubic Hermite output at " << o.output_rate_hz << " Hz";
  out.integrator = desc.str();
  const double dt_out = 1.0 / o.output_rate_hz;
  double next_out = 0.0;
  auto record = [&](double t, const State& y) {
    out.time_s.push_back(t);
    out.rebound_m.push_back(y[DriveModel::kRebound] - r.state[DriveModel::kRebound]);
    out.twist_rad.push_back(m.wheelTwist(y) - twist0);
    out.traction_n.push_back(m.outputs<double>(y, q0, q0).traction_force_n - traction0);
  };
  out.stats = dormandPrince45(f, 0.0, y0, o.duration_s, o.integrator,
                              [&](double ta, const State& ya, const State& fa, double tb, const State& yb, const State& fb) {
                                out.final_state = yb;
                                while (next_out <= tb + 1e-12 * o.duration_s) {
                                  record(next_out, hermite(ta, ya, fa, tb, yb, fb, std::max(ta, next_out)));
                                  next_out += dt_out;
                                }
                              });

  // Limit cycle: compare the amplitudes of the last two sixths of the record.
  const std::size_t n = out.time_s.size(), w = n / 6;
  LimitCycle& c = out.cycle;
  const double x1 = amplitude(out.rebound_m, n - 2 * w, n - w), x2 = amplitude(out.rebound_m, n - w, n);
  const double t1 = amplitude(out.twist_rad, n - 2 * w, n - w), t2 = amplitude(out.twist_rad, n - w, n);
  c.rebound_amplitude_m = x2;
  c.twist_amplitude_rad = t2;
  c.traction_amplitude_n = amplitude(out.traction_n, n - w, n);
  // Initial disturbance of each signal; below 1e-6 of it an oscillation has died out (what
  // remains is round-off, whose window ratios mean nothing).
  constexpr double kDeadFraction = 1e-6;
  const double x0 = std::abs(out.rebound_m.front()) + 1e-300;
  const double tw0 = std::max(std::abs(out.twist_rad.front()), 1e-300);
  const double ratio_x = x1 > 0 ? x2 / x1 : 0.0, ratio_t = t1 > 0 ? t2 / t1 : 0.0;
  const bool torsion_dominates = t2 / tw0 >= x2 / x0;
  c.window_amplitude_ratio = torsion_dominates ? ratio_t : ratio_x;
  c.frequency_hz = dominantFrequency(slice(torsion_dominates ? out.twist_rad : out.rebound_m, n - w, n), o.output_rate_hz);
  // Which oscillation: by frequency, nearest the linear rebound or first torsion mode.
  const StabilityResult lin = linearStability(m, r);
  const auto* reb = lin.mode("rebound");
  const auto* tor = lin.mode("torsion 1");
  if (reb && tor)
    c.mode = std::abs(c.frequency_hz - reb->frequency_hz) < std::abs(c.frequency_hz - tor->frequency_hz) ? "rebound" : "torsion";
  else
    c.mode = torsion_dominates ? "torsion" : "rebound";
  constexpr double kSteadyBand = 0.03;  // window amplitudes within 3 %: a steady oscillation
  if ((x2 < kDeadFraction * x0 && t2 < kDeadFraction * tw0) || c.window_amplitude_ratio < 1 - kSteadyBand)
    c.state = "decays";
  else if (c.window_amplitude_ratio > 1 + kSteadyBand)
    c.state = "grows";
  else
    c.state = "limit cycle";
  c.exists = c.state == "limit cycle";
  return out;
}

EnergyBalance energyBalance(const DriveModel& m, const DriveModel::State<double>& y0, double duration, double h) {
  requirePositive("energy.duration", duration);
  requirePositive("energy.time_step", h);
  using State = DriveModel::State<double>;
  const double q0 = m.staticLoad();
  const auto f = [&](double, const State& y) { return m.derivative<double>(y, q0, q0); };
  const long pairs = std::max(1L, std::lround(duration / (2 * h)));
  EnergyBalance e;
  State y = y0;
  e.energy_start_j = m.energy(y);
  auto p = [&](const State& s) { return m.power(s, q0, q0); };
  for (long k = 0; k < pairs; ++k) {
    const State ya = y, yb = rk4Step(f, 0.0, ya, h), yc = rk4Step(f, 0.0, yb, h);
    const auto pa = p(ya), pb = p(yb), pc = p(yc);
    e.input_j += h / 3 * (pa.input_w + 4 * pb.input_w + pc.input_w);
    e.dissipated_j += h / 3 * (pa.dissipation_w + 4 * pb.dissipation_w + pc.dissipation_w);
    y = yc;
  }
  e.energy_end_j = m.energy(y);
  e.end_state = y;
  return e;
}

HopfDiagram hopfDiagram(const DriveModel& base, HopfParameter param, const std::vector<double>& degrees, double kappa,
                        const FreeMotionOptions& o) {
  require(!degrees.empty(), "hopf.degrees", 0.0, "at least one damping degree");
  HopfDiagram d;
  d.parameter = param;
  d.creepage_ratio = kappa;
  d.speed_m_s = speedAtCreepageRatio(base, kappa);
  const double s_target = kappa * base.creep().adhesionLimit(d.speed_m_s, base.staticLoad()).creepage;
  for (double z : degrees) {
    DriveParameters dp = base.drive();
    dp.speed_m_s = d.speed_m_s;
    (param == HopfParameter::kCoupling ? dp.coupling_damping_degree : dp.guidance_damping_degree) = z;
    dp.coupling_damping_nms_rad.reset();
    dp.guidance_damping_ns_m.reset();
    const DriveModel m = base.withDrive(dp);
    const auto regimes = stationaryRegimes(m);
    require(!regimes.empty(), "hopf.creepage_ratio", kappa, "a stationary regime exists at this creepage ratio");
    const StationaryRegime* r = &regimes.front();
    for (const auto& g : regimes)
      if (std::abs(g.creepage - s_target) < std::abs(r->creepage - s_target)) r = &g;
    HopfPoint pt;
    pt.damping_degree = z;
    pt.max_real_part = linearStability(m, *r).max_real_part;
    pt.cycle = freeMotion(m, *r, o).cycle;
    d.points.push_back(pt);
  }
  for (std::size_t k = 1; k < d.points.size(); ++k) {
    const double a = d.points[k - 1].max_real_part, b = d.points[k].max_real_part;
    if ((a > 0) != (b > 0)) {
      d.hopf_point = d.points[k - 1].damping_degree +
                     (d.points[k].damping_degree - d.points[k - 1].damping_degree) * a / (a - b);
      break;
    }
  }
  return d;
}

}  // namespace wheelset
