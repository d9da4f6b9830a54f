#include "shooting.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "parameter_difference.hpp"
#include "spectrum.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation {

void ShootingOptions::validate(const std::string& field) const {
  require(segments >= 1 && segments <= 64, field + ".segments", segments, "1 <= " + field + ".segments <= 64");
  require(steps_per_period == 0 ||
              (steps_per_period >= 8 * segments && steps_per_period % segments == 0 && steps_per_period <= 200000),
          field + ".steps_per_period", steps_per_period,
          field + ".steps_per_period is 0 (automatic) or a multiple of the segments (" + std::to_string(segments) +
              "), at least 8 per segment and at most 200000");
}

const char* toString(CycleEvent e) {
  switch (e) {
    case CycleEvent::kNone: return "";
    case CycleEvent::kFold: return "fold";
    case CycleEvent::kPeriodDoubling: return "period doubling";
    case CycleEvent::kNeimarkSacker: return "Neimark-Sacker";
    case CycleEvent::kHopf: return "Hopf";
  }
  return "?";
}

namespace detail {

namespace {

// RK4 with the variational equations Phi' = J Phi integrated by the same stages, Phi in
// Eigen::Matrix<double, N, N>: N fixed (the drive's 9 states) lets Eigen unroll and vectorise
// the 9 x 9 products, Eigen::Dynamic serves every other size. Preallocated stages and
// coefficient-wise (lazy) products: the variational step runs n^3 flops four times per step;
// for a state of ~10 the allocations and the blocked GEMM's packing would cost more than the
// products themselves.
template <int N>
Vector variationalFlow(const DynamicalSystem& s, const Vector& x0, const Parameters& p, double h, int steps,
                       Matrix& phi) {
  using Square = Eigen::Matrix<double, N, N>;
  const int n = static_cast<int>(x0.size());
  Square f = Square::Identity(n, n), l1(n, n), l2(n, n), l3(n, n), l4(n, n), stage(n, n);
  Matrix jacobian(n, n);  // the system's df/dx (its interface's dynamic matrix)
  const Eigen::Map<const Square> j(jacobian.data(), n, n);
  Vector x = x0, xs(n);
  for (int k = 0; k < steps; ++k) {
    if ((k & 255) == 0) checkCancelled("cycle shooting (RK4 steps)");
    const Vector k1 = s.rhs(x, p, &jacobian);
    l1.noalias() = j.lazyProduct(f);
    xs = x + 0.5 * h * k1;
    const Vector k2 = s.rhs(xs, p, &jacobian);
    stage = f + 0.5 * h * l1;
    l2.noalias() = j.lazyProduct(stage);
    xs = x + 0.5 * h * k2;
    const Vector k3 = s.rhs(xs, p, &jacobian);
    stage = f + 0.5 * h * l2;
    l3.noalias() = j.lazyProduct(stage);
    xs = x + h * k3;
    const Vector k4 = s.rhs(xs, p, &jacobian);
    stage = f + h * l3;
    l4.noalias() = j.lazyProduct(stage);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    f += (h / 6.0) * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
  }
  phi = f;
  return x;
}

// The drive's state size (continuation/drive_system.hpp), the one whose branches are long.
constexpr int kFixedVariationalSize = 9;

}  // namespace

Vector flow(const DynamicalSystem& s, const Vector& x0, const Parameters& p, double duration, int steps, Matrix* phi) {
  const double h = duration / steps;
  if (phi) {
    if (x0.size() == kFixedVariationalSize) return variationalFlow<kFixedVariationalSize>(s, x0, p, h, steps, *phi);
    return variationalFlow<Eigen::Dynamic>(s, x0, p, h, steps, *phi);
  }
  Vector x = x0, xs(x0.size());
  for (int k = 0; k < steps; ++k) {
    const Vector k1 = s.rhs(x, p);
    xs = x + 0.5 * h * k1;
    const Vector k2 = s.rhs(xs, p);
    xs = x + 0.5 * h * k2;
    const Vector k3 = s.rhs(xs, p);
    xs = x + h * k3;
    const Vector k4 = s.rhs(xs, p);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

Vector flowParameterDerivative(const DynamicalSystem& s, const Vector& x, const Parameters& p, int which,
                               double duration, int steps) {
  const double h = s.parameterStep(which, p);
  auto at = [&](double k) {
    Parameters q = p;
    (which == 0 ? q.primary : q.secondary) += k * h;
    return flow(s, x, q, duration, steps);
  };
  return parameterDifference(at, h);
}

ShootingLayout layoutOf(const DynamicalSystem& s, const ShootingOptions& so, const Vector& x, const Parameters& p,
                        double period, int fixed_steps) {
  so.validate();
  int steps = fixed_steps > 0 ? fixed_steps : so.steps_per_period;
  if (steps == 0) {
    Matrix j;
    (void)s.rhs(x, p, &j);
    double fastest = 0;
    for (const auto& lambda : sortedEigenvalues(j)) fastest = std::max(fastest, std::abs(lambda));
    constexpr int kMaxAutoSteps = 100000;  // a bound on the work: 2.5e5 RK4 steps per period
    const double wanted = std::ceil(period * fastest / ShootingOptions::kMaxStepPhase);
    steps = static_cast<int>(std::clamp(wanted, double(ShootingOptions::kMinAutoSteps), double(kMaxAutoSteps)));
  }
  const int per_segment = std::max(8, (steps + so.segments - 1) / so.segments);
  return ShootingLayout{s.dimension(), so.segments, per_segment};
}

Parameters cycleParameters(const ShootingLayout& l, const Vector& u, const Parameters& base) {
  Parameters p = base;
  p.primary = u[l.parameterIndex()];
  return p;
}

Vector shootingResidual(const DynamicalSystem& s, const ShootingLayout& l, const Vector& u, const Parameters& base,
                        const Vector& phase_point, const Vector& phase_direction, Matrix* jacobian,
                        std::vector<Matrix>* phis) {
  const int n = l.n, m = l.m;
  const double period = u[l.periodIndex()];
  const Parameters p = cycleParameters(l, u, base);
  Vector r(n * m + 1);
  if (jacobian) jacobian->setZero(n * m + 1, n * m + 2);
  if (phis) phis->assign(m, Matrix());
  for (int k = 0; k < m; ++k) {
    const Vector xk = u.segment(k * n, n);
    const int next = (k + 1) % m;
    Matrix phi;
    const Vector end = flow(s, xk, p, period / m, l.steps_per_segment, jacobian ? &phi : nullptr);
    r.segment(k * n, n) = end - u.segment(next * n, n);
    if (!jacobian) continue;
    jacobian->block(k * n, k * n, n, n) += phi;
    jacobian->block(k * n, next * n, n, n) -= Matrix::Identity(n, n);
    // d(end)/dT: the vector field at the end, per segment duration T/m (the RK4 map's own
    // derivative differs by O(h^4), which Newton's method does not notice).
    jacobian->block(k * n, l.periodIndex(), n, 1) = s.rhs(end, p) / m;
    jacobian->block(k * n, l.parameterIndex(), n, 1) =
        flowParameterDerivative(s, xk, p, 0, period / m, l.steps_per_segment);
    if (phis) (*phis)[static_cast<std::size_t>(k)] = std::move(phi);
  }
  // Poincaré's condition on x_0 (phase vectors of size n), or one on all the segment starts (size n m).
  const int np = static_cast<int>(phase_direction.size());
  r[n * m] = phase_direction.dot(u.head(np) - phase_point);
  if (jacobian) jacobian->block(n * m, 0, 1, np) = phase_direction.transpose();
  return r;
}

namespace {
// A multiplier this close to the unit circle (relative) is on it: the monodromy of a converged
// cycle is good to ~1e-8, its trivial multiplier is 1 to that.
constexpr double kUnitCircle = 1e-7;
}  // namespace

void setMultipliers(Cycle& c, std::vector<Complex> multipliers) {
  std::sort(multipliers.begin(), multipliers.end(),
            [](const Complex& a, const Complex& b) { return std::abs(a) > std::abs(b); });
  c.multipliers = std::move(multipliers);
  const int n = static_cast<int>(c.multipliers.size());
  c.trivial_index = 0;
  for (int k = 1; k < n; ++k)
    if (std::abs(c.multipliers[k] - 1.0) < std::abs(c.multipliers[c.trivial_index] - 1.0)) c.trivial_index = k;
  c.unstable = 0;
  for (int k = 0; k < n; ++k)
    if (k != c.trivial_index && std::abs(c.multipliers[k]) > 1.0 + kUnitCircle) ++c.unstable;
}

Cycle makeCycle(const DynamicalSystem& s, const ShootingLayout& l, const Vector& u, const Parameters& base,
                const std::vector<Matrix>& phis) {
  const int n = l.n, m = l.m;
  Cycle c;
  c.steps_per_period = l.steps_per_segment * m;
  c.parameters = cycleParameters(l, u, base);
  c.period_s = u[l.periodIndex()];
  for (int k = 0; k < m; ++k) c.segment_starts.push_back(u.segment(k * n, n));
  Matrix mono = Matrix::Identity(n, n);
  for (int k = 0; k < m; ++k) mono = phis[static_cast<std::size_t>(k)] * mono;
  Eigen::EigenSolver<Matrix> es(mono, false);
  if (es.info() != Eigen::Success) throw ConvergenceError("Floquet multipliers (Eigen's QR iteration on the monodromy)");
  setMultipliers(c, std::vector<Complex>(es.eigenvalues().data(), es.eigenvalues().data() + n));
  // Amplitudes over the orbit, at every RK4 step.
  const OrbitSamples orbit = sampleOrbit(s, c);
  const int no = static_cast<int>(s.outputNames().size());
  Vector xmin = orbit.states.front(), xmax = xmin;
  Vector o0 = s.outputs(orbit.states.front(), c.parameters);
  Vector omin = o0, omax = o0, osum = Vector::Zero(no);
  for (std::size_t k = 0; k + 1 < orbit.states.size(); ++k) {  // the last sample is the first again
    const Vector& x = orbit.states[k];
    xmin = xmin.cwiseMin(x);
    xmax = xmax.cwiseMax(x);
    const Vector o = s.outputs(x, c.parameters);
    omin = omin.cwiseMin(o);
    omax = omax.cwiseMax(o);
    osum += o;
  }
  c.state_amplitudes = 0.5 * (xmax - xmin);
  c.output_amplitudes = 0.5 * (omax - omin);
  c.output_means = osum / static_cast<double>(orbit.states.size() - 1);
  return c;
}

int countPeriodDoubling(const Cycle& c) {
  int count = 0;
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    if (k != c.trivial_index && !isComplex(c.multipliers[k]) && c.multipliers[k].real() < -1.0 - kUnitCircle) ++count;
  return count;
}

int countTorus(const Cycle& c) {
  int count = 0;
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    if (k != c.trivial_index && isComplex(c.multipliers[k]) && std::abs(c.multipliers[k]) > 1.0 + kUnitCircle) ++count;
  return count;
}

bool hasSecondUnitMultiplier(const Cycle& c) {
  constexpr double kNearOne = 1e-3;  // a located fold's second multiplier: 1 to the location's accuracy
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    if (k != c.trivial_index && std::abs(c.multipliers[k] - 1.0) < kNearOne) return true;
  return false;
}

double scaledAmplitude(const DynamicalSystem& s, const Cycle& c) {
  return c.state_amplitudes.cwiseQuotient(s.stateScale(c.parameters)).cwiseAbs().maxCoeff();
}

}  // namespace detail

OrbitSamples sampleOrbit(const DynamicalSystem& s, const Cycle& c) {
  const int m = static_cast<int>(c.segment_starts.size());
  require(m >= 1 && c.steps_per_period >= m, "cycle.steps_per_period", c.steps_per_period,
          "the cycle carries its shooting's segments and steps");
  const int steps = c.steps_per_period / m;
  const double h = c.period_s / (m * steps);
  OrbitSamples out;
  for (int k = 0; k < m; ++k) {
    Vector x = c.segment_starts[static_cast<std::size_t>(k)];
    for (int j = 0; j < steps; ++j) {
      out.time_s.push_back((k * steps + j) * h);
      out.states.push_back(x);
      x = detail::flow(s, x, c.parameters, h, 1);
    }
  }
  out.time_s.push_back(c.period_s);
  out.states.push_back(c.segment_starts.front());
  return out;
}

}  // namespace wheelset::continuation
