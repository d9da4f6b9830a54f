#include "wheelset/drive/drive_free_motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "wheelset/numerics/signal_analysis.hpp"
#include "wheelset/numerics/validation.hpp"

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
  // The limit-cycle test fits the amplitude over 4 of 12 windows of at least 100 samples.
  require(o.duration_s * o.output_rate_hz >= 1200, "free_motion.duration", o.duration_s,
          "free_motion.duration * free_motion.output_rate >= 1200 samples");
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

  // Limit cycle: the growth rate of the amplitude over the last four of twelve windows.
  constexpr int kWindows = 12, kFitted = 4;
  const std::size_t n = out.time_s.size(), w = n / kWindows;
  LimitCycle& c = out.cycle;
  std::array<double, kFitted> ax{}, at{};
  for (int k = 0; k < kFitted; ++k) {
    const std::size_t b = n - static_cast<std::size_t>(kFitted - k) * w;
    ax[k] = amplitude(out.rebound_m, b, b + w);
    at[k] = amplitude(out.twist_rad, b, b + w);
  }
  c.rebound_amplitude_m = ax.back();
  c.twist_amplitude_rad = at.back();
  c.traction_amplitude_n = amplitude(out.traction_n, n - w, n);
  // Initial disturbance of each signal; below 1e-6 of it an oscillation has died out (what
  // remains is round-off, whose growth means nothing).
  constexpr double kDeadFraction = 1e-6;
  const double x0 = std::max(std::abs(out.rebound_m.front()), 1e-300);
  const double tw0 = std::max(std::abs(out.twist_rad.front()), 1e-300);
  const bool torsion_dominates = at.back() / tw0 >= ax.back() / x0;
  const auto& a = torsion_dominates ? at : ax;
  const double span_s = static_cast<double>((kFitted - 1) * w) / o.output_rate_hz;
  c.growth_rate_per_s = (a.front() > 0 && a.back() > 0) ? std::log(a.back() / a.front()) / span_s : -1e300;
  c.frequency_hz = dominantFrequency(slice(torsion_dominates ? out.twist_rad : out.rebound_m, n - w, n), o.output_rate_hz);
  // Which oscillation: by frequency, nearest the linear rebound or first torsion mode.
  const StabilityResult lin = linearStability(m, r);
  const auto* reb = lin.mode("rebound");
  const auto* tor = lin.mode("torsion 1");
  if (reb && tor)
    c.mode = std::abs(c.frequency_hz - reb->frequency_hz) < std::abs(c.frequency_hz - tor->frequency_hz) ? "rebound" : "torsion";
  else
    c.mode = torsion_dominates ? "torsion" : "rebound";
  // Amplitude changing by less than 1 % per 2 s: a steady oscillation. Near a Hopf point the
  // growth or decay is slower than that and needs a longer run (duration_s).
  constexpr double kSteadyRate_per_s = 0.005;
  const bool dead = ax.back() < kDeadFraction * x0 && at.back() < kDeadFraction * tw0;
  if (dead || c.growth_rate_per_s < -kSteadyRate_per_s) c.state = "decays";
  else if (c.growth_rate_per_s > kSteadyRate_per_s) c.state = "grows";
  else c.state = "limit cycle";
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

void requireHopfDegrees(const std::vector<double>& degrees, std::string_view field) {
  const std::string f(field);
  require(!degrees.empty(), f, 0.0, "at least one damping degree");
  for (std::size_t k = 0; k < degrees.size(); ++k) {
    // As DriveParameters::validate for the damping degree the diagram sets.
    require(degrees[k] >= 0 && degrees[k] < 1, indexedField(f, k), degrees[k], "0 <= " + f + " < 1 (damping degrees)");
    if (k > 0)
      require(degrees[k] > degrees[k - 1], indexedField(f, k), degrees[k],
              f + " strictly increasing (the crossing is interpolated between neighbours)");
  }
}

double hopfSpeed(const DriveModel& base, double kappa) { return speedAtCreepageRatio(base, kappa); }

HopfPoint hopfPoint(const DriveModel& base, HopfParameter param, double z, double kappa, double speed,
                    const FreeMotionOptions& o) {
  const double s_target = kappa * base.creep().requireAdhesionLimit(speed, base.staticLoad()).creepage;
  DriveParameters dp = base.drive();
  dp.speed_m_s = speed;
  (param == HopfParameter::kCoupling ? dp.coupling_damping_degree : dp.guidance_damping_degree) = z;
  dp.coupling_damping_nms_rad.reset();
  dp.guidance_damping_ns_m.reset();
  const DriveModel m = base.withDrive(dp);
  const auto regimes = stationaryRegimes(m);
  requireInDomain(!regimes.empty(), "case.creepage_ratio", kappa, "a stationary regime exists at this creepage ratio");
  const StationaryRegime* r = &regimes.front();
  for (const auto& g : regimes)
    if (std::abs(g.creepage - s_target) < std::abs(r->creepage - s_target)) r = &g;
  HopfPoint pt;
  pt.damping_degree = z;
  const StabilityResult st = linearStability(m, *r);
  pt.max_real_part = st.max_real_part;
  pt.critical_frequency_hz = st.max_real_part_frequency_hz;
  pt.cycle = freeMotion(m, *r, o).cycle;
  return pt;
}

void locateHopfCrossing(HopfDiagram& d) {
  d.hopf_point = -1;
  d.crossing.clear();
  for (std::size_t k = 1; k < d.points.size(); ++k) {
    const double a = d.points[k - 1].max_real_part, b = d.points[k].max_real_part;
    if ((a > 0) != (b > 0)) {
      d.hopf_point = d.points[k - 1].damping_degree +
                     (d.points[k].damping_degree - d.points[k - 1].damping_degree) * a / (a - b);
      // A complex pair crossing (the same one: its frequency continuous within 10 % between the
      // grid points) is a Hopf bifurcation; a real eigenvalue, a fold; otherwise the leading
      // eigenvalue switched modes between the grid points and the grid is too coarse.
      const double fa = d.points[k - 1].critical_frequency_hz, fb = d.points[k].critical_frequency_hz;
      if (fa > 0 && fb > 0)
        d.crossing = std::abs(fa - fb) <= 0.1 * std::max(fa, fb) ? "Hopf" : "mode switch";
      else
        d.crossing = (fa == 0 && fb == 0) ? "fold" : "mode switch";
      return;
    }
  }
}

HopfDiagram hopfDiagram(const DriveModel& base, HopfParameter param, const std::vector<double>& degrees, double kappa,
                        const FreeMotionOptions& o) {
  requireHopfDegrees(degrees);
  HopfDiagram d;
  d.parameter = param;
  d.creepage_ratio = kappa;
  d.speed_m_s = hopfSpeed(base, kappa);
  for (double z : degrees) d.points.push_back(hopfPoint(base, param, z, kappa, d.speed_m_s, o));
  locateHopfCrossing(d);
  return d;
}

}  // namespace wheelset
