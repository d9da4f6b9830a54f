// The continuation library (wheelset/continuation/) on systems whose bifurcations are known in
// closed form or from the literature, every system with an exact Jacobian written out here:
//   Hopf normal form   z' = (mu + i w) z + sigma z |z|^2 (sigma = -1 and +1): the Hopf point at
//                      mu = 0, its frequency and first Lyapunov coefficient; the cycles' radius
//                      sqrt(-mu / sigma), period 2 pi / w and multiplier exp(-2 mu T);
//   Bautin form        r' = r (mu + r^2 - r^4), theta' = w: the subcritical branch from the Hopf
//                      point turns at the fold of cycles mu = -1/4, r^2 = 1/2, onto the stable
//                      outer cycles r^2 = (1 + sqrt(1 + 4 mu)) / 2;
//   Lur'e system       x''' + alpha x'' + x' + x = x^2: the Hopf point at alpha = 1 (Routh-Hurwitz),
//                      the period doubling at alpha = 0.6303, period 6.364 (Kuznetsov's MatCont
//                      tutorial; confirmed by an independent shooting code), and the doubled cycle
//                      past it, found from a time simulation;
//   fold of equilibria x' = p - x^2, y' = -y: the fold at p = 0 where the branch turns;
// and the options' validation, naming the field. Expected values are closed forms, the literature
// or computed here independently of the library, never the library's own output.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "fold_system_differences.hpp"
#include "rejected_field.hpp"
#include "wheelset/continuation/cycle_continuation.hpp"
#include "wheelset/continuation/equilibrium_continuation.hpp"
#include "wheelset/continuation/two_parameter.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::continuation {
namespace {

using std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// The systems.

// x' = mu x - w y + sigma x rho, y' = w x + mu y + sigma y rho, rho = x^2 + y^2; mu = primary.
class HopfNormalForm : public DynamicalSystem {
 public:
  HopfNormalForm(double omega, double sigma) : omega_(omega), sigma_(sigma) {}
  int dimension() const override { return 2; }
  Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian) const override {
    const double mu = p.primary, rho = x[0] * x[0] + x[1] * x[1];
    Vector f(2);
    f << mu * x[0] - omega_ * x[1] + sigma_ * x[0] * rho, omega_ * x[0] + mu * x[1] + sigma_ * x[1] * rho;
    if (jacobian) {
      jacobian->resize(2, 2);
      *jacobian << mu + sigma_ * (rho + 2 * x[0] * x[0]), -omega_ + 2 * sigma_ * x[0] * x[1],
          omega_ + 2 * sigma_ * x[0] * x[1], mu + sigma_ * (rho + 2 * x[1] * x[1]);
    }
    return f;
  }

 private:
  double omega_, sigma_;
};

// r' = r (mu + nu r^2 - r^4), theta' = w in Cartesian form: x' = x g - w y, y' = y g + w x,
// g = mu + nu rho - rho^2, rho = x^2 + y^2; dg/dx = 2 x (nu - 2 rho); mu = primary, nu = secondary
// (nu = 1 in the one-parameter tests).
class BautinForm : public DynamicalSystem {
 public:
  explicit BautinForm(double omega) : omega_(omega) {}
  int dimension() const override { return 2; }
  Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian) const override {
    const double rho = x[0] * x[0] + x[1] * x[1], nu = p.secondary;
    const double g = p.primary + nu * rho - rho * rho, dg = 2 * (nu - 2 * rho);  // dg/dx_k = dg x_k
    Vector f(2);
    f << x[0] * g - omega_ * x[1], x[1] * g + omega_ * x[0];
    if (jacobian) {
      jacobian->resize(2, 2);
      *jacobian << g + dg * x[0] * x[0], -omega_ + dg * x[0] * x[1], omega_ + dg * x[0] * x[1], g + dg * x[1] * x[1];
    }
    return f;
  }

 private:
  double omega_;
};

// Two oscillators, the second driven by the first's energy: z1' = (mu + i w1) z1 - z1 |z1|^2,
// z2' = (nu + a |z1|^2 + i w2) z2 - z2 |z2|^2 (z1 = x1 + i y1, z2 = x2 + i y2; mu = primary,
// nu = secondary). On the cycle |z1|^2 = mu, z2 = 0 the z2 plane is linear with exponents
// nu + a mu +- i w2: a Neimark-Sacker point at mu = -nu / a.
class DrivenOscillators : public DynamicalSystem {
 public:
  DrivenOscillators(double w1, double w2, double a) : w1_(w1), w2_(w2), a_(a) {}
  int dimension() const override { return 4; }
  Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian) const override {
    const double rho1 = x[0] * x[0] + x[1] * x[1], rho2 = x[2] * x[2] + x[3] * x[3];
    const double g1 = p.primary - rho1, g2 = p.secondary + a_ * rho1 - rho2;
    Vector f(4);
    f << g1 * x[0] - w1_ * x[1], w1_ * x[0] + g1 * x[1], g2 * x[2] - w2_ * x[3], w2_ * x[2] + g2 * x[3];
    if (jacobian) {
      jacobian->resize(4, 4);
      *jacobian << g1 - 2 * x[0] * x[0], -w1_ - 2 * x[0] * x[1], 0, 0,  //
          w1_ - 2 * x[0] * x[1], g1 - 2 * x[1] * x[1], 0, 0,             //
          2 * a_ * x[0] * x[2], 2 * a_ * x[1] * x[2], g2 - 2 * x[2] * x[2], -w2_ - 2 * x[2] * x[3],
          2 * a_ * x[0] * x[3], 2 * a_ * x[1] * x[3], w2_ - 2 * x[2] * x[3], g2 - 2 * x[3] * x[3];
    }
    return f;
  }

 private:
  double w1_, w2_, a_;
};

// Lur'e: x' = y, y' = z, z' = -alpha z - beta y - x + x^2; alpha = primary, beta = secondary.
class LureSystem : public DynamicalSystem {
 public:
  int dimension() const override { return 3; }
  Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian) const override {
    const double alpha = p.primary, beta = p.secondary;
    Vector f(3);
    f << x[1], x[2], -alpha * x[2] - beta * x[1] - x[0] + x[0] * x[0];
    if (jacobian) {
      jacobian->resize(3, 3);
      *jacobian << 0, 1, 0, 0, 0, 1, -1 + 2 * x[0], -beta, -alpha;
    }
    return f;
  }
};

// x' = p - x^2, y' = -y; p = primary.
class FoldSystem : public DynamicalSystem {
 public:
  int dimension() const override { return 2; }
  Vector rhs(const Vector& x, const Parameters& p, Matrix* jacobian) const override {
    Vector f(2);
    f << p.primary - x[0] * x[0], -x[1];
    if (jacobian) {
      jacobian->resize(2, 2);
      *jacobian << -2 * x[0], 0, 0, -1;
    }
    return f;
  }
};

Vector vec(std::initializer_list<double> v) {
  Vector x(static_cast<int>(v.size()));
  int k = 0;
  for (double c : v) x[k++] = c;
  return x;
}

// The non-trivial multipliers of a cycle (all but trivial_index).
std::vector<std::complex<double>> nontrivial(const Cycle& c) {
  std::vector<std::complex<double>> out;
  for (int k = 0; k < static_cast<int>(c.multipliers.size()); ++k)
    if (k != c.trivial_index) out.push_back(c.multipliers[k]);
  return out;
}

std::vector<std::size_t> eventsOf(const EquilibriumBranch& b, EquilibriumEvent e) {
  std::vector<std::size_t> out;
  for (std::size_t i : b.special)
    if (b.points[i].event == e) out.push_back(i);
  return out;
}
std::vector<std::size_t> eventsOf(const CycleBranch& b, CycleEvent e) {
  std::vector<std::size_t> out;
  for (std::size_t i : b.special)
    if (b.cycles[i].event == e) out.push_back(i);
  return out;
}

// No fold, period doubling or Neimark-Sacker point on the branch but of kind `except` (kHopf, the
// start of a branch from a Hopf point, is not one of them).
void expectNoOtherCycleEvents(const CycleBranch& b, CycleEvent except = CycleEvent::kNone) {
  for (CycleEvent e : {CycleEvent::kFold, CycleEvent::kPeriodDoubling, CycleEvent::kNeimarkSacker})
    if (e != except) { EXPECT_TRUE(eventsOf(b, e).empty()) << toString(e); }
}
// The index of the branch's one special cycle of kind e, the others absent; b.cycles.size() when
// there is not exactly one.
std::size_t theOnlyCycleEvent(const CycleBranch& b, CycleEvent e) {
  expectNoOtherCycleEvents(b, e);
  const auto found = eventsOf(b, e);
  EXPECT_EQ(found.size(), 1u) << toString(e);
  return found.size() == 1 ? found.front() : b.cycles.size();
}

double radiusOf(const Cycle& c) { return c.segment_starts.front().head(2).norm(); }

// ---------------------------------------------------------------------------------------------
// Tolerances.

// The 2x2 and 3x3 eigenvalue problems are solved to round-off (~1e-15 of |lambda| ~ 2).
constexpr double kEigenvalueTolerance = 1e-12;
// The Hopf test function Re lambda = mu (normal forms) is linear along the branch, so the secant
// lands on it to the corrector's tolerance (newton_tolerance 1e-9 on the scaled update).
constexpr double kHopfLocationTolerance = 1e-8;
// l1 from central differences of the exact Jacobian (steps 1e-4 for B, 1e-3 for C): the Hopf
// normal form's Jacobian is quadratic (the Lur'e system's linear), so the differences carry
// round-off only, eps |J| / h^2 ~ 1e-9.
constexpr double kLyapunovTolerance = 1e-6;
// With a quintic term (Bautin) the Jacobian is quartic and C's second differences, step
// h = 1e-3 / max|q_k| ~ 1.4e-3, carry truncation ~h^2 (~2e-6) times its fourth derivative (~10).
constexpr double kQuinticLyapunovTolerance = 3e-5;
// The cycles: RK4 over 400 steps a period (w h = 0.016) rotates with a relative phase error
// ~(w h)^4 / 120 ~ 5e-10 and a radial error far below it; Newton stops at 1e-9 (scaled).
constexpr double kPeriodTolerance = 1e-7;      // relative
constexpr double kRadiusTolerance = 1e-6;      // |r - r_exact|, r from the cycle's x_0
constexpr double kMultiplierTolerance = 1e-6;  // absolute, of multipliers of size ~1
// Half peak-to-peak from samples at every RK4 step: each extreme may fall up to half a step
// (pi / N of phase) from a sample, r (1 - cos(pi / N)) ~ r (pi / N)^2 / 2 low.
double amplitudeSamplingTolerance(int steps_per_period) {
  EXPECT_GT(steps_per_period, 0);  // the cycle's own shooting steps, never the automatic 0
  return 0.5 * (pi / steps_per_period) * (pi / steps_per_period) + 1e-8;
}
// Near the Hopf point the cycles are tiny and their multiplier ~1: radius, multiplier and
// stability are checked where mu is at least this far from it (r >= 0.03, |m - 1| > 5e-3).
constexpr double kAwayFromHopf = 1e-3;

constexpr double kOmega = 2.0;

// The last step of a branch is the fraction of the tangent step that reaches the bound, corrected
// on its arclength hyperplane rather than on p = bound: it ends off the bound by the branch's
// curvature times that step squared, below 1e-3 for steps <= max_step = 5e-2 here.
constexpr double kBoundLandingTolerance = 1e-3;
// No point lies outside the bounds by more than round-off.
constexpr double kInsideBoundsTolerance = 1e-12;

double primaryOf(const EquilibriumPoint& e) { return e.parameters.primary; }
double primaryOf(const Cycle& c) { return c.parameters.primary; }

template <class Points>
void expectWithinBoundsEndingAt(const Points& points, double lo, double hi, double bound) {
  ASSERT_FALSE(points.empty());
  for (const auto& pt : points) {
    EXPECT_GE(primaryOf(pt), lo - kInsideBoundsTolerance);
    EXPECT_LE(primaryOf(pt), hi + kInsideBoundsTolerance);
  }
  EXPECT_NEAR(primaryOf(points.back()), bound, kBoundLandingTolerance);
}

ContinuationOptions branchOptions(double lo, double hi, int direction) {
  ContinuationOptions o;
  o.parameter_min = lo;
  o.parameter_max = hi;
  o.direction = direction;
  return o;
}

// ---------------------------------------------------------------------------------------------
// 5. The systems' exact Jacobians against central differences.

// differenceJacobian: step 1e-6 (1 + |x|), truncation h^2 |f'''| / 6 ~ 1e-11 and round-off
// eps |f| / h ~ 1e-9 at the states used (|x| <= 1.5).
constexpr double kDifferenceJacobianTolerance = 1e-7;

void expectExactJacobian(const DynamicalSystem& s, const Vector& x, const Parameters& p) {
  Matrix exact;
  (void)s.rhs(x, p, &exact);
  const Matrix diff = differenceJacobian(s, x, p);
  ASSERT_EQ(exact.rows(), s.dimension());
  ASSERT_EQ(exact.cols(), s.dimension());
  EXPECT_LT((exact - diff).cwiseAbs().maxCoeff(), kDifferenceJacobianTolerance * (1 + exact.cwiseAbs().maxCoeff()))
      << "exact\n" << exact << "\ndifferences\n" << diff;
}

TEST(NormalFormSystems, ExactJacobiansMatchDifferences) {
  const std::vector<Vector> states2 = {vec({0, 0}), vec({0.3, -0.7}), vec({-1.1, 0.4}), vec({0.9, 0.8})};
  for (const Vector& x : states2) {
    for (double mu : {-0.4, 0.0, 0.3}) {
      SCOPED_TRACE("x = (" + std::to_string(x[0]) + ", " + std::to_string(x[1]) + "), p = " + std::to_string(mu));
      expectExactJacobian(HopfNormalForm(kOmega, -1), x, {mu, 0});
      expectExactJacobian(HopfNormalForm(kOmega, +1), x, {mu, 0});
      expectExactJacobian(BautinForm(kOmega), x, {mu, 1.0});
      expectExactJacobian(BautinForm(kOmega), x, {mu, -0.7});
      expectExactJacobian(FoldSystem(), x, {mu, 0});
    }
  }
  for (const Vector& x : {vec({0, 0, 0}), vec({0.7, -0.3, 0.5}), vec({-0.4, 1.2, -0.9})})
    for (double alpha : {0.6, 1.0}) expectExactJacobian(LureSystem(), x, {alpha, 1.0});
  for (const Vector& x : {vec({0, 0, 0, 0}), vec({0.6, -0.2, 0.3, 0.5}), vec({-0.9, 0.4, -0.7, 0.1})})
    for (double mu : {-0.3, 0.2}) expectExactJacobian(DrivenOscillators(2.0, 1.3, 1.0), x, {mu, -0.2});
}

// ---------------------------------------------------------------------------------------------
// 1. The Hopf normal form.

// l1 as the library normalises it (Kuznetsov (3.20), <p, q> = 1, |q| = 1): with q = (1, -i)/sqrt 2,
// C(q, q, q̄) = 2 sigma [2 (q.q̄) q + (q.q) q̄] = 4 sigma q (q.q = 0, q.q̄ = 1 unconjugated), B = 0,
// so l1 = 4 sigma / (2 w) = 2 sigma / w. In z = x + i y, Re(c1) / w = sigma / w: the coordinate
// of x = z q + conj(z q) with |q| = 1 is (x + i y) / sqrt 2, which doubles the cubic coefficient.
double expectedLyapunov(double sigma, double omega) { return 2 * sigma / omega; }

// The one Hopf point on the equilibrium branch from (x0, p0) (a failure and no event if there is
// not exactly one); the branch in `out`.
EquilibriumPoint theOnlyHopf(const DynamicalSystem& s, const Vector& x0, const Parameters& p0,
                             const ContinuationOptions& o, EquilibriumBranch* out = nullptr) {
  const EquilibriumBranch b = continueEquilibria(s, x0, p0, o);
  const auto hopf = eventsOf(b, EquilibriumEvent::kHopf);
  if (out) *out = b;
  if (hopf.size() != 1) {
    ADD_FAILURE() << hopf.size() << " Hopf points on the branch, not one";
    return {};
  }
  return b.points[hopf.front()];
}
// The normal forms' origin from mu = -0.5 up to 0.5 (Hopf normal form), -0.2 to 0.2 (Bautin, nu = 1).
EquilibriumPoint hopfOfNormalForm(const DynamicalSystem& s, EquilibriumBranch* out = nullptr) {
  return theOnlyHopf(s, vec({0, 0}), {-0.5, 0}, branchOptions(-0.5, 0.5, +1), out);
}
EquilibriumPoint hopfOfBautin(const BautinForm& s) {
  return theOnlyHopf(s, vec({0, 0}), {-0.2, 1.0}, branchOptions(-0.2, 0.2, +1));
}

class HopfNormalFormTest : public ::testing::TestWithParam<double> {};

TEST_P(HopfNormalFormTest, EquilibriumBranchHasOneHopfPointAtZero) {
  const double sigma = GetParam();
  const HopfNormalForm s(kOmega, sigma);
  EquilibriumBranch b;
  const EquilibriumPoint h = hopfOfNormalForm(s, &b);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  EXPECT_EQ(b.end, BranchEnd::kParameterBound);
  EXPECT_TRUE(eventsOf(b, EquilibriumEvent::kFold).empty());
  EXPECT_NEAR(b.points.front().parameters.primary, -0.5, 1e-12);
  expectWithinBoundsEndingAt(b.points, -0.5, 0.5, 0.5);

  EXPECT_NEAR(h.parameters.primary, 0.0, kHopfLocationTolerance);
  EXPECT_NEAR(h.hopf_frequency_rad_s, kOmega, kEigenvalueTolerance + kHopfLocationTolerance);
  EXPECT_NEAR(h.first_lyapunov, expectedLyapunov(sigma, kOmega), kLyapunovTolerance);
  EXPECT_EQ(h.first_lyapunov < 0, sigma < 0);

  // q: A q = i w q, |q| = 1.
  ASSERT_EQ(h.critical_vector_re.size(), 2);
  ASSERT_EQ(h.critical_vector_im.size(), 2);
  const Eigen::VectorXcd q = h.critical_vector_re.cast<std::complex<double>>() +
                             std::complex<double>(0, 1) * h.critical_vector_im.cast<std::complex<double>>();
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  Matrix a;
  (void)s.rhs(h.state, h.parameters, &a);
  EXPECT_LT((a.cast<std::complex<double>>() * q - std::complex<double>(0, kOmega) * q).norm(), 1e-7);

  // Every point: the origin, eigenvalues mu +- i w, stable below the Hopf point.
  for (const EquilibriumPoint& e : b.points) {
    const double mu = e.parameters.primary;
    EXPECT_LT(e.state.norm(), 1e-12) << "mu = " << mu;
    ASSERT_EQ(e.eigenvalues.size(), 2u);
    for (const auto& l : e.eigenvalues) {
      EXPECT_NEAR(l.real(), mu, kEigenvalueTolerance);
      EXPECT_NEAR(std::abs(l.imag()), kOmega, kEigenvalueTolerance);
    }
    if (std::abs(mu) > kHopfLocationTolerance) { EXPECT_EQ(e.unstable, mu > 0 ? 2 : 0) << "mu = " << mu; }
  }
}

TEST_P(HopfNormalFormTest, CyclesFromTheHopfPointFollowTheClosedForm) {
  const double sigma = GetParam();
  const HopfNormalForm s(kOmega, sigma);
  const EquilibriumPoint h = hopfOfNormalForm(s);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  // Supercritical: the cycles live at mu > 0; subcritical: at mu < 0.
  const int side = sigma < 0 ? +1 : -1;
  const ShootingOptions so;
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(-0.5, 0.5, side), so);
  ASSERT_GE(b.cycles.size(), 10u);
  EXPECT_EQ(b.end, BranchEnd::kParameterBound);
  expectWithinBoundsEndingAt(b.cycles, -0.5, 0.5, 0.5 * side);
  expectNoOtherCycleEvents(b);

  const double period = 2 * pi / kOmega;
  int checked = 0;
  for (const Cycle& c : b.cycles) {
    const double mu = c.parameters.primary;
    SCOPED_TRACE("mu = " + std::to_string(mu));
    EXPECT_GE(mu * side, -kHopfLocationTolerance);
    EXPECT_NEAR(c.period_s, period, kPeriodTolerance * period);
    if (mu * side < kAwayFromHopf) continue;
    ++checked;
    const double r = std::sqrt(-mu / sigma);
    EXPECT_NEAR(radiusOf(c), r, kRadiusTolerance);
    ASSERT_EQ(c.state_amplitudes.size(), 2);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE(c.state_amplitudes[k], r * (1 + 1e-8));
      EXPECT_GE(c.state_amplitudes[k], r * (1 - amplitudeSamplingTolerance(c.steps_per_period)));
    }
    ASSERT_EQ(c.multipliers.size(), 2u);
    ASSERT_GE(c.trivial_index, 0);
    EXPECT_NEAR(std::abs(c.multipliers[c.trivial_index] - 1.0), 0.0, kMultiplierTolerance);
    const auto m = nontrivial(c);
    ASSERT_EQ(m.size(), 1u);
    // Radial linearisation of r' = r (mu + sigma r^2) at r^2 = -mu / sigma: mu + 3 sigma r^2 = -2 mu.
    EXPECT_NEAR(m[0].real(), std::exp(-2 * mu * period), kMultiplierTolerance);
    EXPECT_NEAR(m[0].imag(), 0.0, kMultiplierTolerance);
    EXPECT_EQ(c.stable(), sigma < 0);
    EXPECT_EQ(c.unstable, sigma < 0 ? 0 : 1);
  }
  EXPECT_GE(checked, 8);
}

// From a cycle at mu = 0.25 down towards the Hopf point: the radius sqrt(mu) shrinks monotonically
// to zero, there is no fold of cycles on the way (mu = r^2 turns only in r = 0, the Hopf point,
// where the orbit r -> -r is the same one half a period on), and the branch ends there
// (BranchEnd::kAtEquilibrium).
TEST(HopfNormalFormCycles, BranchTowardsTheHopfPointHasNoFold) {
  const HopfNormalForm s(kOmega, -1);
  const Cycle start = correctCycle(s, vec({0.5, 0}), pi, {0.25, 0});
  ASSERT_NEAR(radiusOf(start), 0.5, kRadiusTolerance);
  const CycleBranch b = continueCycles(s, start, branchOptions(-0.5, 0.5, -1));
  EXPECT_TRUE(eventsOf(b, CycleEvent::kFold).empty());
  double smallest_mu = INFINITY;
  int rising = 0, below_hopf = 0;
  for (std::size_t i = 1; i < b.cycles.size(); ++i) {
    const double mu = b.cycles[i].parameters.primary;
    if (mu > b.cycles[i - 1].parameters.primary + kInsideBoundsTolerance) ++rising;
    if (mu < -kHopfLocationTolerance) ++below_hopf;
    smallest_mu = std::min(smallest_mu, mu);
  }
  EXPECT_EQ(rising, 0) << "cycles where mu rises again";
  EXPECT_EQ(below_hopf, 0) << "cycles at mu < 0, where there are none";
  EXPECT_LT(smallest_mu, 1e-2);  // it gets to the Hopf point (r < 0.1)
  EXPECT_EQ(b.end, BranchEnd::kAtEquilibrium) << toString(b.end);
}

INSTANTIATE_TEST_SUITE_P(Sigma, HopfNormalFormTest, ::testing::Values(-1.0, +1.0),
                         [](const auto& info) { return info.param < 0 ? "Supercritical" : "Subcritical"; });

// ---------------------------------------------------------------------------------------------
// 2. The Bautin form: the subcritical branch turns at the fold of cycles.

// The fold of cycles is located on the tangent's parameter component (linear in r^2 - 1/2 there)
// to the locate tolerance, 1e-10 of the step; the RK4 map's own fold lies off the exact one by
// ~(w h)^4 / 120 ~ 5e-10 (400 steps a period) in mu and in r^2.
constexpr double kCycleFoldParameterTolerance = 1e-8;
constexpr double kCycleFoldRadiusTolerance = 1e-8;  // on r^2
// The multiplier exp(T (mu + 3 r^2 - 5 r^4)) is 1 at the fold: stability is checked off it.
constexpr double kAwayFromFold = 0.02;  // in r^2: |multiplier - 1| >= ~0.1
// The residual of the radial equation at the cycle's x_0: the RK4 fixed point is off the exact
// cycle by far less (phase and radial errors ~1e-9), and Newton's last update is below 1e-9.
constexpr double kCycleConditionTolerance = 1e-7;

TEST(BautinForm, SubcriticalBranchTurnsAtTheFoldOfCyclesOntoTheStableOuterCycles) {
  const BautinForm s(kOmega);
  const EquilibriumPoint h = hopfOfBautin(s);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  EXPECT_NEAR(h.parameters.primary, 0.0, kHopfLocationTolerance);
  // Cubic coefficient +1; the quintic term only at the 1e-5 level of the differences.
  EXPECT_NEAR(h.first_lyapunov, expectedLyapunov(+1, kOmega), kQuinticLyapunovTolerance);

  const ShootingOptions so;
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(-0.5, 0.25, -1), so);
  EXPECT_EQ(b.end, BranchEnd::kParameterBound);
  const std::size_t fold_index = theOnlyCycleEvent(b, CycleEvent::kFold);
  ASSERT_LT(fold_index, b.cycles.size());
  const Cycle& fold = b.cycles[fold_index];
  EXPECT_NEAR(fold.parameters.primary, -0.25, kCycleFoldParameterTolerance);
  EXPECT_NEAR(radiusOf(fold) * radiusOf(fold), 0.5, kCycleFoldRadiusTolerance);
  // The branch never goes below the fold, and ends on the outer branch at mu = 0.25.
  const double period = 2 * pi / kOmega;
  int inner = 0, outer = 0;
  bool past_fold = false;
  for (std::size_t i = 0; i < b.cycles.size(); ++i) {
    const Cycle& c = b.cycles[i];
    const double mu = c.parameters.primary, r2 = radiusOf(c) * radiusOf(c);
    SCOPED_TRACE("cycle " + std::to_string(i) + ": mu = " + std::to_string(mu) + ", r^2 = " + std::to_string(r2));
    EXPECT_GE(mu, -0.25 - kCycleFoldParameterTolerance);
    if (i == fold_index) past_fold = true;
    EXPECT_NEAR(c.period_s, period, kPeriodTolerance * period);
    if (std::abs(mu) < kAwayFromHopf && !past_fold) continue;  // the tiny cycles at the Hopf point
    // The cycle condition mu + r^2 - r^4 = 0, and the side of the fold: inner before, outer after.
    EXPECT_NEAR(mu + r2 - r2 * r2, 0.0, kCycleConditionTolerance);
    if (std::abs(r2 - 0.5) > kAwayFromFold) { EXPECT_EQ(r2 > 0.5, past_fold); }
    const auto m = nontrivial(c);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_NEAR(m[0].real(), std::exp(period * (mu + 3 * r2 - 5 * r2 * r2)), kMultiplierTolerance);
    if (std::abs(r2 - 0.5) < kAwayFromFold) continue;
    if (past_fold) {
      ++outer;
      EXPECT_TRUE(c.stable());
    } else {
      ++inner;
      EXPECT_FALSE(c.stable());
      EXPECT_EQ(c.unstable, 1);
    }
  }
  EXPECT_GE(inner, 3);
  EXPECT_GE(outer, 3);
  // The last cycle: the outer one at mu = 0.25, r^2 = (1 + sqrt 2) / 2.
  expectWithinBoundsEndingAt(b.cycles, -0.5, 0.25, 0.25);
  const double mu_end = b.cycles.back().parameters.primary;
  EXPECT_NEAR(radiusOf(b.cycles.back()), std::sqrt((1 + std::sqrt(1 + 4 * mu_end)) / 2), kRadiusTolerance);
}

// ---------------------------------------------------------------------------------------------
// 3. The Lur'e system: Hopf point, period doubling, the doubled cycle.

// Literature (Kuznetsov's MatCont tutorial, the Lur'e system with beta = 1): period doubling at
// alpha = 0.6303 with period 6.364 (both to the digits given: half a unit of the last digit).
constexpr double kLiteraturePdAlpha = 0.6303, kLiteraturePdAlphaTolerance = 5e-5;
constexpr double kLiteraturePdPeriod = 6.364, kLiteraturePdPeriodTolerance = 5e-4;
// Independent shooting (single shooting, RK4 with 2000 steps a period, phase y = 0, bisection on
// the multiplier through -1; written apart from the library): alpha_PD = 0.6303020, T = 6.3640713;
// the library's 400 steps a period change alpha by ~h^4 ~ 1e-7 at most.
constexpr double kIndependentPdAlpha = 0.6303020, kIndependentPdPeriod = 6.3640713;
constexpr double kIndependentPdAlphaTolerance = 1e-6, kIndependentPdPeriodTolerance = 1e-6;
// The same code at alpha = 0.61: the doubled cycle's period 12.7316204 (multipliers 1, 0.249,
// 0.0017: stable), its crossings of y = 0 downwards at x = 0.8636 and 0.6375.
constexpr double kDoubledAlpha = 0.61, kIndependentDoubledPeriod = 12.7316204;
// l1 at alpha = 1 from Kuznetsov's formula with the exact B (only z' has x^2: B(u, v) = 2 u_0 v_0 e_z),
// evaluated by the independent code: -0.3 (supercritical).
constexpr double kIndependentLureLyapunov = -0.3;
// Re lambda(alpha) is not linear here (slope -1/4 at alpha = 1, smooth): the regula falsi reaches
// the locate tolerance (1e-10) in a few steps; 1e-7 leaves room for the corrector's tolerance.
constexpr double kLureHopfTolerance = 1e-7;

Parameters lure(double alpha) { return {alpha, 1.0}; }
// The origin from alpha = 1.5 down to 0.5 at beta = 1.
EquilibriumPoint hopfOfLure(const LureSystem& s, EquilibriumBranch* out = nullptr) {
  return theOnlyHopf(s, vec({0, 0, 0}), lure(1.5), branchOptions(0.5, 1.5, -1), out);
}

TEST(LureSystem, HopfAtAlphaOneThenPeriodDoublingThenTheDoubledCycle) {
  const LureSystem s;
  // Equilibrium x = 0: lambda^3 + alpha lambda^2 + beta lambda + 1; Routh-Hurwitz: a Hopf point
  // where alpha beta = 1, i.e. alpha = 1 at beta = 1, with lambda = +-i sqrt(beta) = +-i.
  EquilibriumBranch eq;
  const EquilibriumPoint h = hopfOfLure(s, &eq);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  EXPECT_TRUE(eventsOf(eq, EquilibriumEvent::kFold).empty());
  EXPECT_NEAR(h.parameters.primary, 1.0, kLureHopfTolerance);
  EXPECT_NEAR(h.hopf_frequency_rad_s, 1.0, kLureHopfTolerance);
  EXPECT_NEAR(h.first_lyapunov, kIndependentLureLyapunov, kLyapunovTolerance);
  for (const EquilibriumPoint& e : eq.points) {
    const double alpha = e.parameters.primary;
    if (std::abs(alpha - 1) > kLureHopfTolerance) { EXPECT_EQ(e.unstable, alpha < 1 ? 2 : 0) << alpha; }
  }

  const ShootingOptions so;
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(0.6, 1.5, -1), so);
  EXPECT_EQ(b.end, BranchEnd::kParameterBound);
  const std::size_t pd_index = theOnlyCycleEvent(b, CycleEvent::kPeriodDoubling);
  ASSERT_LT(pd_index, b.cycles.size());
  const Cycle& pd = b.cycles[pd_index];
  EXPECT_NEAR(pd.parameters.primary, kLiteraturePdAlpha, kLiteraturePdAlphaTolerance);
  EXPECT_NEAR(pd.period_s, kLiteraturePdPeriod, kLiteraturePdPeriodTolerance);
  EXPECT_NEAR(pd.parameters.primary, kIndependentPdAlpha, kIndependentPdAlphaTolerance);
  EXPECT_NEAR(pd.period_s, kIndependentPdPeriod, kIndependentPdPeriodTolerance);
  // A multiplier -1 there (the located test function, to the locate tolerance's effect on it).
  double nearest_to_minus_one = INFINITY;
  for (const auto& m : nontrivial(pd)) nearest_to_minus_one = std::min(nearest_to_minus_one, std::abs(m + 1.0));
  EXPECT_LT(nearest_to_minus_one, 1e-6);
  // Stable between the Hopf point and the period doubling, unstable past it.
  for (const Cycle& c : b.cycles) {
    const double alpha = c.parameters.primary;
    if (alpha > 1 - kAwayFromHopf) continue;
    if (std::abs(alpha - kIndependentPdAlpha) < 1e-3) continue;
    EXPECT_EQ(c.unstable, alpha < kIndependentPdAlpha ? 1 : 0) << "alpha = " << alpha;
  }

  // Past the doubling: simulate (RK4, h = 0.01, 400 s, then to a downward crossing of y = 0) from
  // an arbitrary start near the orbit; the attractor is the doubled cycle, which correctCycle
  // refines from the doubled period of the period-doubling point.
  const Parameters p = lure(kDoubledAlpha);
  Vector x = vec({0.3, 0.0, -0.3});
  auto rk4 = [&](Vector& u, double dt) {
    const Vector k1 = s.rhs(u, p, nullptr), k2 = s.rhs(u + dt / 2 * k1, p, nullptr),
                 k3 = s.rhs(u + dt / 2 * k2, p, nullptr), k4 = s.rhs(u + dt * k3, p, nullptr);
    u += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  constexpr double kDt = 0.01;
  for (int k = 0; k < 40000; ++k) rk4(x, kDt);
  for (int k = 0; k < 2000; ++k) {
    const double y_before = x[1];
    rk4(x, kDt);
    if (y_before > 0 && x[1] <= 0) break;
  }
  const Cycle doubled = correctCycle(s, x, 2 * pd.period_s, p, so);
  EXPECT_NEAR(doubled.period_s, kIndependentDoubledPeriod, kIndependentPdPeriodTolerance);
  EXPECT_TRUE(doubled.stable());
  // Twice the period of the (unstable) single cycle at the same alpha, yet not that cycle twice:
  // half a period on, the orbit is elsewhere.
  const CycleBranch single = continueCycles(s, pd, branchOptions(kDoubledAlpha, 1.0, -1), so);
  ASSERT_FALSE(single.cycles.empty());
  expectWithinBoundsEndingAt(single.cycles, kDoubledAlpha, 1.0, kDoubledAlpha);
  const Cycle t1 = correctCycle(s, single.cycles.back().segment_starts.front(), single.cycles.back().period_s, p, so);
  EXPECT_FALSE(t1.stable());
  EXPECT_NEAR(doubled.period_s / t1.period_s, 2.0, 0.01);
  const OrbitSamples orbit = sampleOrbit(s, doubled);
  ASSERT_GE(orbit.states.size(), 3u);
  const Vector& start = orbit.states.front();
  double far_at_half = 0;
  for (std::size_t k = 0; k < orbit.states.size(); ++k)
    if (std::abs(orbit.time_s[k] - doubled.period_s / 2) < doubled.period_s / 40)
      far_at_half = std::max(far_at_half, (orbit.states[k] - start).norm());
  EXPECT_GT(far_at_half, 0.1);
  // Closed: the last sample before T, one RK4 step on, is back at the start (to Newton's tolerance).
  Vector last = orbit.states[orbit.states.size() - 2];
  rk4(last, orbit.time_s.back() - orbit.time_s[orbit.time_s.size() - 2]);
  EXPECT_LT((last - start).norm(), 1e-8);
}

// ---------------------------------------------------------------------------------------------
// A Neimark-Sacker point in closed form: the driven oscillators' cycle |z1|^2 = mu, period
// T = 2 pi / w1, multipliers 1, exp(-2 mu T) and exp((nu + a mu +- i w2) T).

// The test function |m| - 1 = exp((nu + a mu) T) - 1 is smooth, located to 1e-10 of the step; the
// RK4 map's transverse exponent is off by ~(w2 h)^4 / 120 ~ 1e-10 (400 steps a period).
constexpr double kNeimarkSackerTolerance = 1e-8;

TEST(DrivenOscillators, CycleBranchHasANeimarkSackerPointAtMuMinusNuOverA) {
  constexpr double kW1 = 2.0, kW2 = 1.3, kA = 1.0, kNu = -0.2;
  const DrivenOscillators s(kW1, kW2, kA);
  const EquilibriumPoint h = theOnlyHopf(s, vec({0, 0, 0, 0}), {-0.5, kNu}, branchOptions(-0.5, 0.5, +1));
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  EXPECT_NEAR(h.parameters.primary, 0.0, kHopfLocationTolerance);
  EXPECT_NEAR(h.hopf_frequency_rad_s, kW1, kEigenvalueTolerance + kHopfLocationTolerance);
  EXPECT_NEAR(h.first_lyapunov, expectedLyapunov(-1, kW1), kLyapunovTolerance);
  const ShootingOptions so;
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(-0.5, 0.5, +1), so);
  EXPECT_EQ(b.end, BranchEnd::kParameterBound);
  const std::size_t ns_index = theOnlyCycleEvent(b, CycleEvent::kNeimarkSacker);
  ASSERT_LT(ns_index, b.cycles.size());
  const double mu_ns = -kNu / kA, period = 2 * pi / kW1;
  const Cycle& ns = b.cycles[ns_index];
  EXPECT_NEAR(ns.parameters.primary, mu_ns, kNeimarkSackerTolerance);
  // The pair on the unit circle at the angle w2 T (mod 2 pi).
  const std::complex<double> expected_pair = std::polar(1.0, kW2 * period);
  double pair_error = INFINITY;
  for (const auto& m : ns.multipliers) pair_error = std::min(pair_error, std::abs(m - expected_pair));
  EXPECT_LT(pair_error, kMultiplierTolerance);
  int checked = 0;
  for (const Cycle& c : b.cycles) {
    const double mu = c.parameters.primary;
    SCOPED_TRACE("mu = " + std::to_string(mu));
    EXPECT_NEAR(c.period_s, period, kPeriodTolerance * period);
    if (mu < kAwayFromHopf) continue;
    EXPECT_NEAR(radiusOf(c), std::sqrt(mu), kRadiusTolerance);
    EXPECT_LT(c.segment_starts.front().tail(2).norm(), kRadiusTolerance);  // z2 = 0
    ASSERT_EQ(c.multipliers.size(), 4u);
    // Sorted by decreasing modulus: the pair, 1, exp(-2 mu T) or 1, the pair, ... : compare as sets.
    const std::complex<double> pair = std::exp(std::complex<double>(kNu + kA * mu, kW2) * period);
    const std::complex<double> radial = std::exp(-2 * mu * period);
    for (const std::complex<double> expected : {std::complex<double>(1.0), radial, pair, std::conj(pair)}) {
      double nearest = INFINITY;
      for (const auto& m : c.multipliers) nearest = std::min(nearest, std::abs(m - expected));
      EXPECT_LT(nearest, kMultiplierTolerance) << expected;
    }
    if (std::abs(mu - mu_ns) > 1e-3) {
      EXPECT_EQ(c.unstable, mu > mu_ns ? 2 : 0);
      ++checked;
    }
  }
  EXPECT_GE(checked, 8);
}

// ---------------------------------------------------------------------------------------------
// 4. The fold of equilibria.

// det(df/dx) = 2 x is linear in x along the branch: located to the corrector's tolerance.
constexpr double kFoldLocationTolerance = 1e-8;

TEST(FoldOfEquilibria, BranchTurnsAtPZero) {
  const FoldSystem s;
  const EquilibriumBranch b = continueEquilibria(s, vec({1, 0}), {1.0, 0}, branchOptions(-1.0, 1.0, -1));
  const auto folds = eventsOf(b, EquilibriumEvent::kFold);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_TRUE(eventsOf(b, EquilibriumEvent::kHopf).empty());
  const EquilibriumPoint& f = b.points[folds.front()];
  EXPECT_NEAR(f.parameters.primary, 0.0, kFoldLocationTolerance * kFoldLocationTolerance + 1e-12);
  EXPECT_NEAR(f.state[0], 0.0, kFoldLocationTolerance);
  // x = +sqrt(p) (stable) before the fold, -sqrt(p) (a saddle) after it; p never negative; the
  // branch ends back at p = 1 on the lower half.
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const EquilibriumPoint& e = b.points[i];
    const double p = e.parameters.primary;
    SCOPED_TRACE("point " + std::to_string(i) + ": p = " + std::to_string(p));
    EXPECT_GE(p, -1e-12);
    EXPECT_NEAR(std::abs(e.state[0]), std::sqrt(std::max(0.0, p)), 1e-8);
    EXPECT_NEAR(e.state[1], 0.0, 1e-12);
    if (i < folds.front()) { EXPECT_GT(e.state[0], 0); }
    if (i > folds.front()) {
      EXPECT_LT(e.state[0], 0);
      EXPECT_EQ(e.unstable, 1);
    }
  }
  EXPECT_EQ(b.end, BranchEnd::kParameterBound);
  expectWithinBoundsEndingAt(b.points, -1.0, 1.0, 1.0);
  EXPECT_NEAR(b.points.back().state[0], -std::sqrt(b.points.back().parameters.primary), 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Two-parameter curves: the Lur'e system's Hopf curve alpha beta = 1, and the Bautin form's Hopf
// curve mu = 0 (l1 = 2 nu / w changes sign at the Bautin point nu = 0) and fold-of-cycles curve
// mu = -nu^2 / 4 (r^2 = nu / 2, where mu + nu r^2 - r^4 = 0 has a double root).

// Kuznetsov's l1 (3.20) for the Lur'e system at a Hopf point of the origin, written out here with
// its exact second derivative (only z' = ... + x^2: B(u, v) = 2 u_0 v_0 e_z; C = 0), |q| = 1.
double lureLyapunov(double alpha, double beta) {
  using C = std::complex<double>;
  Eigen::Matrix3cd a;
  a << 0, 1, 0, 0, 0, 1, -1, -beta, -alpha;
  const double omega = std::sqrt(beta);
  auto eigenvector = [](const Eigen::Matrix3cd& m, C lambda) {
    const Eigen::ComplexEigenSolver<Eigen::Matrix3cd> es(m);
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(es.eigenvalues()[k] - lambda) < std::abs(es.eigenvalues()[best] - lambda)) best = k;
    return Eigen::Vector3cd(es.eigenvectors().col(best));
  };
  Eigen::Vector3cd q = eigenvector(a, C(0, omega));
  q.normalize();
  Eigen::Vector3cd p = eigenvector(a.transpose(), C(0, -omega));
  p /= std::conj(p.dot(q));  // p^H q = 1
  auto b = [](const Eigen::Vector3cd& u, const Eigen::Vector3cd& v) {
    return Eigen::Vector3cd(0, 0, 2.0 * u[0] * v[0]);
  };
  const Eigen::Vector3cd h11 = a.partialPivLu().solve(b(q, q.conjugate()));
  const Eigen::Vector3cd h20 = (C(0, 2 * omega) * Eigen::Matrix3cd::Identity() - a).partialPivLu().solve(b(q, q));
  return (-2.0 * p.dot(b(q, h11)) + p.dot(b(q.conjugate(), h20))).real() / (2 * omega);
}

// The curve's points solve Re lambda_c = 0 to the corrector's tolerance (1e-9 scaled), with
// d Re lambda / d alpha = -1/4 at beta = 1: alpha to ~4e-9.
constexpr double kHopfCurveTolerance = 1e-7;

TEST(TwoParameterCurves, LureHopfCurveIsAlphaBetaOne) {
  const LureSystem s;
  EXPECT_NEAR(lureLyapunov(1.0, 1.0), kIndependentLureLyapunov, 1e-12);  // the two routes agree
  const EquilibriumPoint h = hopfOfLure(s);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  TwoParameterOptions o;
  o.secondary_min = 0.5;
  o.secondary_max = 2.0;
  o.curve = branchOptions(0.2, 3.0, +1);
  const TwoParameterCurve curve = continueHopfCurve(s, h, o);
  ASSERT_GE(curve.points.size(), 10u);
  double beta_lo = INFINITY, beta_hi = -INFINITY;
  for (const CurvePoint& c : curve.points) {
    const double alpha = c.parameters.primary, beta = c.parameters.secondary;
    SCOPED_TRACE("alpha = " + std::to_string(alpha) + ", beta = " + std::to_string(beta));
    EXPECT_NEAR(alpha * beta, 1.0, kHopfCurveTolerance);
    EXPECT_NEAR(c.frequency_rad_s, std::sqrt(beta), kHopfCurveTolerance);
    EXPECT_LT(c.state.norm(), 1e-10);
    EXPECT_NEAR(c.first_lyapunov, lureLyapunov(alpha, beta), kLyapunovTolerance);
    beta_lo = std::min(beta_lo, beta);
    beta_hi = std::max(beta_hi, beta);
  }
  // Both ways from beta = 1, to within a step of both bounds, ordered along the curve.
  EXPECT_LT(beta_lo, 0.5 + 0.1);
  EXPECT_GT(beta_hi, 2.0 - 0.1);
  for (std::size_t i = 1; i < curve.points.size(); ++i)
    EXPECT_GT(curve.points[i].parameters.secondary, curve.points[i - 1].parameters.secondary) << i;
}

TEST(TwoParameterCurves, BautinHopfCurveChangesCriticalityAtNuZero) {
  const BautinForm s(kOmega);
  const EquilibriumPoint h = hopfOfBautin(s);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  TwoParameterOptions o;
  o.secondary_min = -1.0;
  o.secondary_max = 1.5;
  o.curve = branchOptions(-0.5, 0.5, +1);
  const TwoParameterCurve curve = continueHopfCurve(s, h, o);
  ASSERT_GE(curve.points.size(), 10u);
  bool negative = false, positive = false;
  for (const CurvePoint& c : curve.points) {
    const double nu = c.parameters.secondary;
    SCOPED_TRACE("nu = " + std::to_string(nu));
    EXPECT_NEAR(c.parameters.primary, 0.0, kHopfLocationTolerance);
    EXPECT_NEAR(c.frequency_rad_s, kOmega, kHopfCurveTolerance);
    EXPECT_NEAR(c.first_lyapunov, expectedLyapunov(nu, kOmega), kQuinticLyapunovTolerance);
    negative |= c.first_lyapunov < -0.1;
    positive |= c.first_lyapunov > 0.1;
  }
  EXPECT_TRUE(negative && positive) << "the curve crosses the Bautin point nu = 0";
}

// The fold-of-cycles curve: the fold condition (a second multiplier 1) is solved by Newton to
// 1e-9 (scaled), and the RK4 map's fold lies ~(w h)^4 / 120 ~ 5e-10 off the exact one (in mu and
// in r^2, times ~nu^2 further along the curve).
constexpr double kFoldCurveParameterTolerance = 1e-7;
constexpr double kFoldCurveRadiusTolerance = 1e-7;  // on r^2

TEST(TwoParameterCurves, BautinFoldOfCyclesCurveIsMuMinusNuSquaredOverFour) {
  const BautinForm s(kOmega);
  const EquilibriumPoint h = hopfOfBautin(s);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  const ShootingOptions so;
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(-0.5, 0.25, -1), so);
  const std::size_t fold_index = theOnlyCycleEvent(b, CycleEvent::kFold);
  ASSERT_LT(fold_index, b.cycles.size());
  TwoParameterOptions o;
  o.secondary_min = 0.5;
  o.secondary_max = 1.5;
  o.curve = branchOptions(-1.0, 0.0, +1);
  const TwoParameterCurve curve = continueCycleFoldCurve(s, b.cycles[fold_index], o, so);
  ASSERT_GE(curve.points.size(), 10u);
  double nu_lo = INFINITY, nu_hi = -INFINITY;
  for (const CurvePoint& c : curve.points) {
    const double mu = c.parameters.primary, nu = c.parameters.secondary;
    SCOPED_TRACE("mu = " + std::to_string(mu) + ", nu = " + std::to_string(nu));
    EXPECT_NEAR(mu, -nu * nu / 4, kFoldCurveParameterTolerance);
    EXPECT_NEAR(c.period_s, 2 * pi / kOmega, kPeriodTolerance * 2 * pi / kOmega);
    EXPECT_NEAR(c.frequency_rad_s, kOmega, kPeriodTolerance * kOmega);
    EXPECT_NEAR(c.state.head(2).squaredNorm(), nu / 2, kFoldCurveRadiusTolerance);
    ASSERT_EQ(c.output_amplitudes.size(), 2);
    EXPECT_NEAR(c.output_amplitudes[0], std::sqrt(nu / 2),
                std::sqrt(nu / 2) * amplitudeSamplingTolerance(b.cycles[fold_index].steps_per_period) + kFoldCurveRadiusTolerance);
    nu_lo = std::min(nu_lo, nu);
    nu_hi = std::max(nu_hi, nu);
  }
  EXPECT_LT(nu_lo, 0.5 + 0.1);
  EXPECT_GT(nu_hi, 1.5 - 0.1);
}

// Continued towards nu = 0, the fold curve mu = -nu^2 / 4 (r^2 = nu / 2) meets the Hopf curve
// mu = 0 at the Bautin point (0, 0), where its cycles shrink to nothing; past it the curve
// would retrace itself (r -> -r, nu = 2 r^2 turns): it ends there, at equilibrium.
TEST(TwoParameterCurves, BautinFoldOfCyclesCurveEndsAtTheBautinPoint) {
  const BautinForm s(kOmega);
  const EquilibriumPoint h = hopfOfBautin(s);
  ASSERT_EQ(h.event, EquilibriumEvent::kHopf);
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(-0.5, 0.25, -1));
  const std::size_t fold_index = theOnlyCycleEvent(b, CycleEvent::kFold);
  ASSERT_LT(fold_index, b.cycles.size());
  TwoParameterOptions o;
  o.secondary_min = -0.5;
  o.secondary_max = 1.0;
  o.curve = branchOptions(-1.0, 0.5, +1);  // mu up to the Bautin point's 0 and beyond
  const TwoParameterCurve curve = continueCycleFoldCurve(s, b.cycles[fold_index], o);
  EXPECT_EQ(curve.end, BranchEnd::kAtEquilibrium);
  ASSERT_GE(curve.points.size(), 3u);
  double nu_lo = INFINITY;
  for (const CurvePoint& c : curve.points) {
    nu_lo = std::min(nu_lo, c.parameters.secondary);
    EXPECT_GT(c.parameters.secondary, 0) << "no point past the Bautin point";
    EXPECT_NEAR(c.parameters.primary, -c.parameters.secondary * c.parameters.secondary / 4, kFoldCurveParameterTolerance);
  }
  // Its last point a step from the Bautin point: cycles below a tenth of the start's r^2 = 1/2,
  // i.e. nu < 0.1 (kTurnAtBautin of the library, on the amplitude r = sqrt(nu / 2)).
  constexpr double kNearBautin = 0.1 * 0.1 * 1.0;  // nu = 2 r^2 with r < 0.1 sqrt(1/2)
  EXPECT_LT(nu_lo, kNearBautin);
  std::printf("fold curve towards the Bautin point: %zu points, down to nu = %.3g (%s)\n", curve.points.size(), nu_lo,
              toString(curve.end));
}

// The fold-of-cycles system's Jacobian against central differences of its residual, column by
// column, at the fold and, its references moved, a step along the curve (the drive's is checked
// in test_bifurcation_drive): g's row comes from differences of exact Jacobians along the
// bordered systems' null vectors and in the parameters; a missing derivative is an O(1) error.
TEST(TwoParameterCurves, BautinFoldSystemJacobianMatchesDifferences) {
  const BautinForm s(kOmega);
  const EquilibriumPoint h = hopfOfBautin(s);
  const CycleBranch b = continueCyclesFromHopf(s, h, branchOptions(-0.5, 0.25, -1));
  const std::size_t fold_index = theOnlyCycleEvent(b, CycleEvent::kFold);
  ASSERT_LT(fold_index, b.cycles.size());
  CycleFoldSystem f(s, b.cycles[fold_index]);
  const Vector w = f.weights();
  // Central differences, scaled step 1e-5: truncation ~1e-10 of a column; the fold row's own
  // differences (one-sided in the parameters, steps ~1e-6) ~1e-6 of the row.
  constexpr double kScaledStep = 1e-5;
  constexpr double kColumns = 1e-4;  // relative to the Jacobian's norm (weighted)
  auto check = [&](const Vector& u) {
    Matrix j;
    (void)f.residual(u, &j);
    const Matrix d = test::foldSystemDifferences(f, u, kScaledStep);
    const Matrix scale = w.cwiseInverse().asDiagonal();
    const double norm = (d * scale).norm();
    for (int k = 0; k < f.size(); ++k)
      EXPECT_LT((j.col(k) - d.col(k)).norm() / w[k], kColumns * norm) << "column " << k;
    return j;
  };
  const Vector u0 = f.start();
  const Matrix j0 = check(u0);
  Eigen::FullPivLU<Matrix> lu(j0 * w.cwiseInverse().asDiagonal());
  const Vector t = lu.kernel().col(0).cwiseQuotient(w);
  const Vector u1 = u0 + 0.1 * t / t.cwiseProduct(w).norm();
  f.accept(u1);
  (void)check(u1);
}

// ---------------------------------------------------------------------------------------------
// 6. Options validation names the field.

TEST(ContinuationOptionsValidation, NamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto rejected = [](auto change, const std::string& prefix = "continuation") {
    ContinuationOptions o;
    change(o);
    return rejectedField([&] { prefix == "continuation" ? o.validate() : o.validate(prefix); });
  };
  EXPECT_EQ(rejected([](ContinuationOptions&) {}), "");
  EXPECT_EQ(rejected([&](ContinuationOptions& o) { o.parameter_min = nan; }), "continuation.parameter_min");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.parameter_max = INFINITY; }), "continuation.parameter_max");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.parameter_max = o.parameter_min; }), "continuation.parameter_max");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.min_step = -1e-8; }), "continuation.min_step");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.initial_step = 0; }), "continuation.initial_step");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.max_step = -0.1; }), "continuation.max_step");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.initial_step = 2 * o.max_step; }), "continuation.initial_step");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.max_points = 1; }), "continuation.max_points");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.max_newton_iterations = 0; }),
            "continuation.max_newton_iterations");
  EXPECT_EQ(rejected([&](ContinuationOptions& o) { o.newton_tolerance = nan; }), "continuation.newton_tolerance");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.parameter_weight = 0; }), "continuation.parameter_weight");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.locate_tolerance = -1; }), "continuation.locate_tolerance");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.max_locate_iterations = 0; }),
            "continuation.max_locate_iterations");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.direction = 0; }), "continuation.direction");
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.direction = 2; }), "continuation.direction");
  // The caller's prefix.
  EXPECT_EQ(rejected([](ContinuationOptions& o) { o.max_step = 0; }, "cycles"), "cycles.max_step");
  // The continuations validate their options before any work.
  ContinuationOptions bad;
  bad.min_step = -1;
  EXPECT_EQ(rejectedField([&] { (void)continueEquilibria(FoldSystem(), vec({1, 0}), {1.0, 0}, bad); }),
            "continuation.min_step");
}

TEST(TwoParameterOptionsValidation, NamesTheField) {
  const LureSystem s;
  EquilibriumPoint h = equilibriumPoint(s, vec({0, 0, 0}), lure(1.0));
  h.event = EquilibriumEvent::kHopf;
  h.hopf_frequency_rad_s = 1.0;
  auto rejected = [&](auto change) {
    TwoParameterOptions o;
    change(o);
    return rejectedField([&] { (void)continueHopfCurve(s, h, o); });
  };
  EXPECT_EQ(rejected([](TwoParameterOptions& o) { o.secondary_min = NAN; }), "two_parameter.secondary_min");
  EXPECT_EQ(rejected([](TwoParameterOptions& o) { o.secondary_max = -1; }), "two_parameter.secondary_max");
  EXPECT_EQ(rejected([](TwoParameterOptions& o) { o.curve.max_step = 0; }), "two_parameter.curve.max_step");
  EquilibriumPoint not_hopf = h;
  not_hopf.event = EquilibriumEvent::kNone;
  EXPECT_EQ(rejectedField([&] { (void)continueHopfCurve(s, not_hopf, TwoParameterOptions{}); }), "two_parameter.start");
}

TEST(ShootingOptionsValidation, NamesTheField) {
  auto rejected = [](int segments, int steps) {
    ShootingOptions so;
    so.segments = segments;
    so.steps_per_period = steps;
    return rejectedField([&] { so.validate(); });
  };
  EXPECT_EQ(rejected(4, 400), "");
  EXPECT_EQ(rejected(1, 8), "");
  EXPECT_EQ(rejected(0, 400), "shooting.segments");
  EXPECT_EQ(rejected(-2, 400), "shooting.segments");
  EXPECT_EQ(rejected(4, 401), "shooting.steps_per_period");  // not a multiple of the segments
  EXPECT_EQ(rejected(4, 28), "shooting.steps_per_period");   // 7 < 8 steps a segment
  EXPECT_EQ(rejected(4, -400), "shooting.steps_per_period");
  EXPECT_EQ(rejected(65, 6500), "shooting.segments");             // at most 64
  EXPECT_EQ(rejected(1, 200001), "shooting.steps_per_period");     // at most 200000
  ShootingOptions so;
  so.segments = 0;
  EXPECT_EQ(rejectedField([&] { so.validate("cycles.shooting"); }), "cycles.shooting.segments");
  // The cycle routines validate them, and correctCycle its period guess, before any work.
  EXPECT_EQ(rejectedField([&] { (void)correctCycle(LureSystem(), vec({0.1, 0, 0}), 6.3, lure(0.9), so); }),
            "shooting.segments");
  EXPECT_EQ(rejectedField([&] { (void)correctCycle(LureSystem(), vec({0.1, 0, 0}), -6.3, lure(0.9)); }),
            "cycle.period_guess");
}

}  // namespace
}  // namespace wheelset::continuation
