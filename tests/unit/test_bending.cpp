// Bending of the driving wheelset (MODEL.md §2): free–free beam limits, rigid-body line,
// exact vs modal, symmetry with the crown in the middle, an independent finite-element
// discretisation, and the (uncalibrated) comparison with the published frequencies.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fe_reference.hpp"
#include "wheelset/wheelset/bending_model.hpp"
#include "wheelset/parameters/published.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;
using Chain = ContinuumChain<BendingField>;

constexpr double kClosedFormRelTol = 1e-9;  // bisection to 1e-13; beta_n l known to 1e-10
constexpr double kOrthogonalityTol = 1e-9;  // 12-point Gauss–Legendre on short segments
constexpr double kSymmetryRelTol = 1e-9;    // exact mirror symmetry, round-off only

double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }
WheelsetParameters reference() { return WheelsetParameters::reference(); }

TEST(BendingChain, FreeFreeUniformBeamHasTheClassicalRoots) {
  const double l = 2.784, ei = 2.2e7, mu = 285.0;
  const double beta_l[] = {4.730040745, 7.853204624, 10.995607838, 14.137165491};
  const Chain chain(l, {ei, mu}, {{0.642, {0.0, 0.0}}, {1.0, {0.0, 0.0}}}, l / 8);
  const auto modes = chain.modes(4);
  ASSERT_EQ(modes.size(), 6u);
  EXPECT_TRUE(modes[0].rigid && modes[1].rigid);
  for (int n = 0; n < 4; ++n) {
    const double expected = beta_l[n] * beta_l[n] / (2 * pi * l * l) * std::sqrt(ei / mu);
    EXPECT_LT(relErr(modes[2 + n].frequencyHz(), expected), kClosedFormRelTol) << "mode " << n + 1;
  }
}

TEST(BendingModel, ModesAreMassOrthonormal) {
  for (bool boxes : {false, true}) {
    const BendingModel model(reference(), boxes);
    const auto modes = model.modes(4);
    for (std::size_t m = 0; m < modes.size(); ++m)
      for (std::size_t n = 0; n < modes.size(); ++n)
        EXPECT_NEAR(model.chain().massProduct(modes[m], modes[n]), m == n ? 1.0 : 0.0, kOrthogonalityTol)
            << m << "," << n << (boxes ? " with axle boxes" : "");
  }
}

TEST(BendingModel, LowFrequencyReceptanceIsTheRigidBodyLine) {
  // At 0.5 Hz the elastic modes add (f / f1)^2 ~ 5e-5 relative to the rigid-body response.
  constexpr double kRigidLineRelTol = 1e-3;
  const WheelsetParameters p = reference();
  const BendingModel model(p);
  // Rigid body: mass, centre of mass and pitch inertia of axle + bodies.
  const double mu = p.axleMassPerLength(), l = p.axle_length_m;
  struct B { double x, m, j; };
  const B bodies[] = {{p.wheel1Position(), p.wheelMass(), p.wheelDiametralInertia()},
                      {p.wheel2Position(), p.wheelMass(), p.wheelDiametralInertia()},
                      {p.crown_position_m, p.crown_mass_kg, p.crownDiametralInertia()}};
  double mass = mu * l, moment = mu * l * l / 2;
  for (const B& b : bodies) {
    mass += b.m;
    moment += b.m * b.x;
  }
  const double xg = moment / mass;
  double inertia = mu * (std::pow(l - xg, 3) + std::pow(xg, 3)) / 3;
  for (const B& b : bodies) inertia += b.m * (b.x - xg) * (b.x - xg) + b.j;
  const double w = 2 * pi * 0.5;
  const double x1 = p.wheel1Position(), x2 = p.wheel2Position();
  for (const auto& [loads, f1, f2] : {std::tuple{model.symmetricLoad(), 1.0, 1.0}, std::tuple{model.antisymmetricLoad(), 1.0, -1.0}}) {
    const auto t = model.exactReceptance(FrequencyGrid({0.5}), 0.0, loads, model.wheelProbes());
    const double force = f1 + f2, torque = f1 * (x1 - xg) + f2 * (x2 - xg);
    for (int c = 0; c < 2; ++c) {
      const double x = c == 0 ? x1 : x2;
      const double expected = -(force / mass + (x - xg) * torque / inertia) / (w * w);
      EXPECT_LT(std::abs(t.columns[c][0] - expected) / std::abs(expected), kRigidLineRelTol);
    }
  }
}

TEST(BendingModel, WittrickWilliamsCountStepsByOneAtEachRoot) {
  constexpr double kSide = 1e-6;  // relative offset, far above the root tolerance
  const BendingModel model(reference(), true);
  const auto modes = model.modes(3);
  for (std::size_t n = 2; n < modes.size(); ++n) {
    EXPECT_EQ(model.chain().modesBelow(modes[n].omega_rad_s * (1 - kSide)), static_cast<int>(n));
    EXPECT_EQ(model.chain().modesBelow(modes[n].omega_rad_s * (1 + kSide)), static_cast<int>(n) + 1);
  }
}

TEST(BendingModel, ModalReceptanceConvergesToTheExactOneBelowTruncation) {
  WheelsetParameters p = reference();
  p.modal_damping_ratio = 0.0;
  const BendingModel model(p);
  const auto modes = model.modes(2);
  std::vector<double> f;
  for (double x = 5.0; x < 0.8 * modes[3].frequencyHz(); x += 0.5)
    if (std::abs(x - modes[2].frequencyHz()) > 0.03 * modes[2].frequencyHz()) f.push_back(x);
  const FrequencyGrid grid(f);
  // Normalised by the largest exact value on the grid; rigid terms are identical in both routes.
  // The missing modes' residual flexibility against the grid's largest (near-resonant) value:
  constexpr double kTwoModeRelTol = 1e-3;     // next mode 436 Hz, (73/436)^2 / ~17 = 2e-3 at most
  constexpr double kTwentyModeRelTol = 1e-7;  // next mode above 20 kHz
  for (const auto& loads : {model.symmetricLoad(), model.antisymmetricLoad()}) {
    const auto exact = model.exactReceptance(grid, 0.0, loads, model.wheelProbes());
    for (int col = 0; col < 2; ++col) {
      double previous = 1e300;
      for (int n : {2, 5, 20}) {
        const auto modal = model.modalReceptance(grid, n, loads, model.wheelProbes());
        double num = 0, den = 0;
        for (std::size_t i = 0; i < grid.size(); ++i) {
          num = std::max(num, std::abs(modal.columns[col][i] - exact.columns[col][i]));
          den = std::max(den, std::abs(exact.columns[col][i]));
        }
        const double err = num / den;
        std::cout << "bending " << exact.names[col] << ": " << n << " elastic modes, max rel. difference " << err << "\n";
        EXPECT_LT(err, previous);
        previous = err;
        if (n == 2) {
          EXPECT_LT(err, kTwoModeRelTol);
        }
        if (n == 20) {
          EXPECT_LT(err, kTwentyModeRelTol);
        }
      }
    }
  }
}

TEST(BendingModel, CrownInTheMiddleSeparatesSymmetricAndAntisymmetricModes) {
  WheelsetParameters p = reference();
  p.crown_position_m = 0.5 * p.axle_length_m;
  const BendingModel model(p, true);
  const auto modes = model.modes(2);
  EXPECT_NEAR(model.symmetryIndex(modes[2]), 1.0, kSymmetryRelTol);
  EXPECT_NEAR(model.symmetryIndex(modes[3]), -1.0, kSymmetryRelTol);
  const auto grid = FrequencyGrid::linear(5.0, 600.0, 300);
  const auto sym = model.exactReceptance(grid, 0.02, model.symmetricLoad(), model.wheelProbes());
  const auto anti = model.exactReceptance(grid, 0.02, model.antisymmetricLoad(), model.wheelProbes());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_LT(std::abs(sym.columns[0][i] - sym.columns[1][i]), kSymmetryRelTol * std::abs(sym.columns[0][i]));
    EXPECT_LT(std::abs(anti.columns[0][i] + anti.columns[1][i]), kSymmetryRelTol * std::abs(anti.columns[0][i]));
  }
  // Off centre, the symmetric excitation also drives the antisymmetric response.
  const BendingModel off(reference(), true);
  const auto s_off = off.exactReceptance(FrequencyGrid({150.0}), 0.02, off.symmetricLoad(), off.wheelProbes());
  EXPECT_GT(std::abs(s_off.columns[0][0] - s_off.columns[1][0]), 0.01 * std::abs(s_off.columns[0][0]));
}

TEST(BendingModel, FiniteElementsConvergeToTheExactFrequencies) {
  // Hermite cubic elements with consistent mass: frequency error ~ h^4.
  // 100 elements: ~2e-8 for mode 3 (finer meshes reach the FE eigensolver's round-off floor,
  // ~1e-9, where the h^4 ratio is lost).
  constexpr double kFineMeshRelTol = 1e-7;
  // Dense generalised eigensolver: absolute error ~ eps ||K|| / ||M|| in w^2, largest relative
  // to the lowest mode; ~1e-8 at 100 elements (mode 1 then comes out 1.3e-8 low).
  constexpr double kFeRoundOff = 5e-8;
  constexpr double kOrderLow = 12.0, kOrderHigh = 20.0;  // h^4 ratio 16 per halving
  const WheelsetParameters p = reference();
  const BendingModel model(p, true);
  const auto exact = model.modes(3);
  const double ei = p.material.youngs_modulus_pa * p.bendingMoment();
  const double mid = 0.5 * p.axle_length_m;
  const std::vector<test::FeBody> bodies = {
      {p.wheel1Position(), p.wheelMass(), p.wheelDiametralInertia()},
      {p.wheel2Position(), p.wheelMass(), p.wheelDiametralInertia()},
      {p.crown_position_m, p.crown_mass_kg, p.crownDiametralInertia()},
      {mid - p.axle_box_half_spacing_m, p.axle_box_mass_kg, 0.0},
      {mid + p.axle_box_half_spacing_m, p.axle_box_mass_kg, 0.0}};
  std::vector<double> errors;
  for (int n : {25, 50, 100}) {
    const auto fe = test::feBendingFrequencies(p.axle_length_m, ei, p.axleMassPerLength(), bodies, n);
    for (int m = 2; m <= 4; ++m) EXPECT_GT(fe[m], exact[m].frequencyHz() * (1 - kFeRoundOff)) << "FE converges from above";
    errors.push_back(relErr(fe[4], exact[4].frequencyHz()));
  }
  std::cout << "bending FE errors (mode 3): " << errors[0] << " " << errors[1] << " " << errors[2] << "\n";
  EXPECT_LT(errors.back(), kFineMeshRelTol);
  EXPECT_GT(errors[1] / errors[2], kOrderLow);
  EXPECT_LT(errors[1] / errors[2], kOrderHigh);
}

TEST(BendingModel, WearRaisesTheBendingFrequencies) {
  WheelsetParameters p = reference();
  p.wear = WearState::kNew;
  const auto fresh = BendingModel(p).modes(2);
  p.wear = WearState::kWorn;
  const auto worn = BendingModel(p).modes(2);
  for (int n = 2; n <= 3; ++n) EXPECT_LT(fresh[n].frequencyHz(), worn[n].frequencyHz());
}

TEST(BendingModel, AxleBoxesLowerTheFrequenciesToTheQuotedValues) {
  // Adding mass without stiffness lowers every natural frequency (Rayleigh's quotient). The
  // README quotes, new wheels and reference crown, 69.59 / 153.43 Hz with the axle boxes
  // (without: 72.99 / 154.11 Hz, pinned by the regression test); the exact values are checked
  // against independent finite elements (FiniteElementsConvergeToTheExactFrequencies, with
  // boxes) and pinned here to half a unit of the last quoted digit.
  constexpr double kQuotedTolHz = 0.005;  // two decimals quoted
  const auto bare = BendingModel(reference(), false).modes(2);
  const BendingModel boxed(reference(), true);
  const auto with = boxed.modes(2);
  for (int n = 2; n <= 3; ++n) EXPECT_LT(with[n].frequencyHz(), bare[n].frequencyHz()) << n;
  EXPECT_GT(boxed.symmetryIndex(with[2]), 0.9);
  EXPECT_LT(boxed.symmetryIndex(with[3]), -0.9);
  EXPECT_NEAR(with[2].frequencyHz(), 69.59, kQuotedTolHz);
  EXPECT_NEAR(with[3].frequencyHz(), 153.43, kQuotedTolHz);
}

TEST(BendingModel, RecordsTheDeviationFromThePublishedBendingFrequencies) {
  // Not calibrated yet (lema.md): the uniform beam gives about 73 Hz and 154 Hz, -9 % and
  // -28 %. This test records the deviation and guards it against unintended model changes.
  constexpr double kRecordedDeviationTol_pct = 1.5;  // lema.md quotes the deviations rounded
  const auto modes = BendingModel(reference()).modes(2);
  const double d_sym = 100 * (modes[2].frequencyHz() / published::kBendingSymmetricHz - 1);
  const double d_anti = 100 * (modes[3].frequencyHz() / published::kBendingAntisymmetricHz - 1);
  RecordProperty("symmetric_hz", std::to_string(modes[2].frequencyHz()));
  RecordProperty("antisymmetric_hz", std::to_string(modes[3].frequencyHz()));
  std::cout << "bending: " << modes[2].frequencyHz() << " Hz vs " << published::kBendingSymmetricHz << " (" << d_sym
            << " %), " << modes[3].frequencyHz() << " Hz vs " << published::kBendingAntisymmetricHz << " (" << d_anti
            << " %)\n";
  EXPECT_NEAR(d_sym, -9.0, kRecordedDeviationTol_pct);
  EXPECT_NEAR(d_anti, -28.0, kRecordedDeviationTol_pct);
  const BendingModel model(reference());
  EXPECT_GT(model.symmetryIndex(modes[2]), 0.9);   // first elastic mode: symmetric
  EXPECT_LT(model.symmetryIndex(modes[3]), -0.9);  // second: antisymmetric
}

}  // namespace
}  // namespace wheelset
