// Torsion of the driving wheelset (MODEL.md §1): closed-form limits, exact vs modal, symmetry,
// an independent finite-element discretisation, wear trend, and the published frequencies.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fe_reference.hpp"
#include "wheelset/parameters/published.hpp"
#include "wheelset/wheelset/torsion_model.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;
using Chain = ContinuumChain<TorsionField>;

// Bisection stops at 1e-13 relative width; closed forms are then met to round-off.
constexpr double kClosedFormRelTol = 1e-9;
// Shaft inertia set to 1e-10 of the disc inertia: the massless-shaft formula is exact to that order.
constexpr double kMasslessShaftRelTol = 1e-7;
// 12-point Gauss–Legendre on segments far shorter than a wavelength: orthogonality to round-off.
constexpr double kOrthogonalityTol = 1e-9;
// The lema.md set was fitted to the published torsion frequencies; the issue asks for 1 %.
constexpr double kPublishedTorsionRelTol = 0.01;
// lema.md states the ring model reproduces the fitted wheel inertias within 0.2 kg m^2.
constexpr double kWheelInertiaTol_kgm2 = 0.2;

double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

WheelsetParameters reference() { return WheelsetParameters::reference(); }

TEST(TorsionChain, UniformFreeShaftHasFrequenciesNcOver2l) {
  const double l = 2.784, s = 1.7e7, mu = 1.65;
  const double c = std::sqrt(s / mu);
  // Bodies of zero inertia at the wheel and crown seats: structure without mass.
  const Chain chain(l, {s, mu}, {{0.642, {0.0}}, {0.708, {0.0}}, {2.142, {0.0}}}, l / 8);
  const auto modes = chain.modes(4);
  ASSERT_EQ(modes.size(), 5u);
  EXPECT_TRUE(modes[0].rigid);
  for (int n = 1; n <= 4; ++n)
    EXPECT_LT(relErr(modes[n].frequencyHz(), n * c / (2 * l)), kClosedFormRelTol) << "mode " << n;
}

TEST(TorsionChain, TwoDiscsOnAMasslessShaft) {
  const double l = 2.784, a = 0.642, s = 1.7e7, j1 = 180.0, j2 = 150.0;
  const double mu = 1e-10 * j1 / l;
  const Chain chain(l, {s, mu}, {{a, {j1}}, {l - a, {j2}}}, l / 8);
  const double k = s / (l - 2 * a);
  const double expected_hz = std::sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * pi);
  EXPECT_LT(relErr(chain.modes(1)[1].frequencyHz(), expected_hz), kMasslessShaftRelTol);
}

TEST(TorsionModel, ReferenceWheelsetMatchesThePublishedFrequencies) {
  const auto modes = TorsionModel(reference()).modes(2);
  const double f1 = modes[1].frequencyHz(), f2 = modes[2].frequencyHz();
  RecordProperty("first_hz", std::to_string(f1));
  RecordProperty("second_hz", std::to_string(f2));
  std::cout << "torsion, new wheels: " << f1 << " Hz (published " << published::kTorsionFirstHz << "), " << f2
            << " Hz (published " << published::kTorsionSecondHz << ")\n";
  EXPECT_LT(relErr(f1, published::kTorsionFirstHz), kPublishedTorsionRelTol);
  EXPECT_LT(relErr(f2, published::kTorsionSecondHz), kPublishedTorsionRelTol);
}

TEST(TorsionModel, ModesAreMassOrthonormal) {
  const TorsionModel model(reference());
  const auto modes = model.modes(4);
  for (std::size_t m = 0; m < modes.size(); ++m)
    for (std::size_t n = 0; n < modes.size(); ++n)
      EXPECT_NEAR(model.chain().massProduct(modes[m], modes[n]), m == n ? 1.0 : 0.0, kOrthogonalityTol)
          << m << "," << n;
}

TEST(TorsionModel, RigidModeIsUniformRotationOfTheTotalInertia) {
  const TorsionModel model(reference());
  const auto rigid = model.modes(0)[0];
  EXPECT_NEAR(model.chain().modeState(rigid, 1.3)[0], 1.0 / std::sqrt(model.totalInertia()), 1e-12);
}

TEST(TorsionModel, WittrickWilliamsCountStepsByOneAtEachRoot) {
  // Just below a root the count equals the mode's index, just above it is one more.
  constexpr double kSide = 1e-6;  // relative offset, far above the root tolerance
  const TorsionModel model(reference());
  const auto modes = model.modes(3);
  for (std::size_t n = 1; n < modes.size(); ++n) {
    EXPECT_EQ(model.chain().modesBelow(modes[n].omega_rad_s * (1 - kSide)), static_cast<int>(n));
    EXPECT_EQ(model.chain().modesBelow(modes[n].omega_rad_s * (1 + kSide)), static_cast<int>(n) + 1);
  }
}

TEST(TorsionModel, WearRaisesTheTorsionFrequencies) {
  WheelsetParameters p = reference();
  std::vector<std::vector<ChainMode>> by_wear;
  for (WearState w : {WearState::kNew, WearState::kHalfWorn, WearState::kWorn}) {
    p.wear = w;
    by_wear.push_back(TorsionModel(p).modes(2));
  }
  for (int n = 1; n <= 2; ++n) {
    EXPECT_LT(by_wear[0][n].frequencyHz(), by_wear[1][n].frequencyHz()) << "mode " << n;
    EXPECT_LT(by_wear[1][n].frequencyHz(), by_wear[2][n].frequencyHz()) << "mode " << n;
  }
}

TEST(WheelGeometry, RingModelReproducesTheFittedWheelInertias) {
  WheelsetParameters p = reference();
  const std::pair<WearState, double> fitted[] = {
      {WearState::kNew, 180.0}, {WearState::kHalfWorn, 143.0}, {WearState::kWorn, 109.6}};
  for (const auto& [w, j] : fitted) {
    p.wear = w;
    EXPECT_NEAR(p.wheelAxialInertia(), j, kWheelInertiaTol_kgm2) << toString(w);
  }
}

TEST(TorsionModel, LowFrequencyReceptanceIsTheRigidInertiaLine) {
  // At 1 Hz the elastic modes add (f / f1)^2 ~ 3e-4 relative to the rigid term -1/(J w^2).
  constexpr double kMassLineRelTol = 2e-3;
  const TorsionModel model(reference());
  const auto t = model.exactReceptance(FrequencyGrid({1.0}), 0.0, model.standardProbes());
  const double w = 2 * pi;
  for (const auto& col : t.columns) EXPECT_LT(std::abs(col[0] - Complex(-1.0 / (model.totalInertia() * w * w))) /
                                                  (1.0 / (model.totalInertia() * w * w)),
                                              kMassLineRelTol);
}

// Elastic part of a receptance: the rigid-mode term (identical in both routes) removed.
std::vector<Complex> elasticPart(const ReceptanceTable& t, int col, double rigid_flexibility) {
  std::vector<Complex> out;
  for (std::size_t i = 0; i < t.frequency_hz.size(); ++i) {
    const double w = 2 * pi * t.frequency_hz[i];
    out.push_back(t.columns[col][i] + rigid_flexibility / (w * w));
  }
  return out;
}

double maxRelativeDifference(const std::vector<Complex>& a, const std::vector<Complex>& ref) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num = std::max(num, std::abs(a[i] - ref[i]));
    den = std::max(den, std::abs(ref[i]));
  }
  return num / den;
}

TEST(TorsionModel, ModalReceptanceConvergesToTheExactOneBelowTruncation) {
  // Undamped, on a grid below 0.8 f_2 that stays 3 % away from the first resonance.
  WheelsetParameters p = reference();
  p.modal_damping_ratio = 0.0;
  const TorsionModel model(p);
  const double f1 = model.modes(1)[1].frequencyHz();
  std::vector<double> f;
  for (double x = 5.0; x < 0.8 * published::kTorsionSecondHz; x += 1.0)
    if (std::abs(x - f1) > 0.03 * f1) f.push_back(x);
  const FrequencyGrid grid(f);
  const double rigid = 1.0 / model.totalInertia();
  const auto exact = model.exactReceptance(grid, 0.0, model.standardProbes());
  // Relative to the first-mode peak on the grid (~17x the static flexibility, 3 % off
  // resonance), the missing modes' residual flexibility is ~ (f1 / f_next)^2 / 17:
  constexpr double kTwoModeRelTol = 1e-3;     // (54.5 / 1130)^2 / 17 = 1.4e-4
  constexpr double kTwentyModeRelTol = 1e-5;  // next mode above 10 kHz: < 2e-6
  for (int col = 0; col < 3; ++col) {
    const auto e = elasticPart(exact, col, rigid);
    double previous = 1e300;
    for (int n : {2, 5, 20}) {
      const double err = maxRelativeDifference(elasticPart(model.modalReceptance(grid, n, model.standardProbes()), col, rigid), e);
      EXPECT_LT(err, previous) << exact.names[col] << " n = " << n;  // more modes, closer
      previous = err;
      if (n == 2) {
        EXPECT_LT(err, kTwoModeRelTol) << exact.names[col];
      }
      if (n == 20) {
        EXPECT_LT(err, kTwentyModeRelTol) << exact.names[col];
      }
      std::cout << exact.names[col] << ": " << n << " elastic modes, max rel. difference " << err << "\n";
    }
  }
}

TEST(TorsionModel, DampedModalAndExactAgreeAtResonance) {
  // Viscous modal damping zeta and hysteretic eta = 2 zeta dissipate alike at resonance.
  constexpr double kResonancePeakRelTol = 0.03;  // two-mode truncation + damping-model difference
  const TorsionModel model(reference());
  const double f1 = model.modes(1)[1].frequencyHz();
  const FrequencyGrid grid({f1});
  const auto m = model.modalReceptance(grid, 2, model.standardProbes());
  const auto e = model.exactReceptance(grid, 2 * reference().modal_damping_ratio, model.standardProbes());
  for (int col = 0; col < 2; ++col)
    EXPECT_LT(std::abs(m.columns[col][0] - e.columns[col][0]) / std::abs(e.columns[col][0]), kResonancePeakRelTol);
}

TEST(TorsionModel, WheelOneHasAnAntiResonanceBelowTheFirstResonanceAndWheelTwoNone) {
  // Undamped receptances are real: an anti-resonance is a sign change without a pole.
  const TorsionModel model(reference());
  const double f1 = model.modes(1)[1].frequencyHz();
  const auto t = model.exactReceptance(FrequencyGrid::linear(1.0, 0.99 * f1, 2000), 0.0, model.standardProbes());
  auto sign_changes = [](const std::vector<Complex>& h) {
    int n = 0;
    for (std::size_t i = 1; i < h.size(); ++i) n += (h[i].real() > 0) != (h[i - 1].real() > 0);
    return n;
  };
  EXPECT_EQ(sign_changes(t.columns[0]), 1) << "wheel 1";
  EXPECT_EQ(sign_changes(t.columns[1]), 0) << "wheel 2";
}

TEST(TorsionModel, CrownInTheMiddleGivesEqualWheelsAndLeavesTheAntisymmetricModeUnexcited) {
  constexpr double kSymmetryRelTol = 1e-9;  // exact mirror symmetry, round-off only
  WheelsetParameters p = reference();
  p.crown_position_m = 0.5 * p.axle_length_m;
  const TorsionModel model(p);
  const auto modes = model.modes(2);
  // Mode 1 (wheels against each other) is antisymmetric: a node at the crown.
  const double at_crown = model.chain().modeState(modes[1], p.crown_position_m)[0];
  const double at_wheel = model.chain().modeState(modes[1], p.wheel1Position())[0];
  EXPECT_LT(std::abs(at_crown), kSymmetryRelTol * std::abs(at_wheel));
  const auto grid = FrequencyGrid::linear(5.0, 800.0, 400);
  for (const auto& t : {model.exactReceptance(grid, 0.02, model.standardProbes()),
                        model.modalReceptance(grid, 2, model.standardProbes())})
    for (std::size_t i = 0; i < grid.size(); ++i)
      EXPECT_LT(std::abs(t.columns[0][i] - t.columns[1][i]), kSymmetryRelTol * std::abs(t.columns[0][i]))
          << t.method << " at " << grid[i] << " Hz";
  // The off-centre reference crown makes the two wheels' receptances differ.
  const TorsionModel asym(reference());
  const auto ta = asym.exactReceptance(FrequencyGrid({30.0}), 0.0, asym.standardProbes());
  EXPECT_GT(std::abs(ta.columns[0][0] - ta.columns[1][0]), 0.1 * std::abs(ta.columns[1][0]));
}

TEST(TorsionModel, FiniteElementsConvergeToTheExactFrequencies) {
  // Linear elements with consistent mass: error ~ (k h)^2 / 12, so it falls by 4 per halving.
  constexpr double kFineMeshRelTol = 1e-5;  // 800 elements: (k h)^2/12 ~ 1e-6 for mode 2
  constexpr double kOrderLow = 3.5, kOrderHigh = 4.5;  // h^2 convergence ratio
  const WheelsetParameters p = reference();
  const auto exact = TorsionModel(p).modes(2);
  const double s = p.material.shear_modulus_pa * p.polarMoment(), mu = p.material.density_kg_m3 * p.polarMoment();
  const std::vector<test::FeBody> bodies = {{p.wheel1Position(), p.wheelAxialInertia()},
                                            {p.wheel2Position(), p.wheelAxialInertia()},
                                            {p.crown_position_m, p.crown_axial_inertia_kgm2}};
  std::vector<double> errors;
  for (int n : {200, 400, 800}) {
    const auto fe = test::feTorsionFrequencies(p.axle_length_m, s, mu, bodies, n);
    errors.push_back(relErr(fe[2], exact[2].frequencyHz()));
    EXPECT_GT(fe[1], exact[1].frequencyHz()) << "FE is stiff: converges from above";
  }
  EXPECT_LT(errors.back(), kFineMeshRelTol);
  EXPECT_GT(errors[0] / errors[1], kOrderLow);
  EXPECT_LT(errors[0] / errors[1], kOrderHigh);
}

}  // namespace
}  // namespace wheelset
