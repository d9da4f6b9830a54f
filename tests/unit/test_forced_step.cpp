// The time-domain forced response's step and its fast right-hand side (issue 10).
// Step convergence: the default RK4 step is chosen by accuracy. On the reference case (rigid
// pads, 4 s transient + 26 s record rounded up to 28 s) each output's RMS at h, h/2 and h/4
// gives the observed order of convergence, and the RMS at the default step h lies within 0.1 %
// of a fine reference (h/8) and of the former default step 5e-5 s. Measured (g++ 12, x86-64),
// at h = 2.5e-4 s relative to h/8: 7e-9 (traction force), 1.4e-7 (motor torque), 2.5e-9 /
// 6e-10 (friction 1 / 2), 3.1e-7 (coupling torque); observed orders 3.9-4.7 (coupling torque
// 8: its h/2 and h/4 errors, 6e-10, are at the h/8 reference's own level).
// Fast right-hand side: with the load terms precomputed per sample and the outputs taken from
// the same evaluation, it equals the template derivative and outputs to round-off.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>

#include "wheelset/drive/adhesion_limit_case.hpp"

namespace wheelset {
namespace {

std::array<double, kDriveOutputs> rmsAtStep(const AdhesionLimitCase& c, double h) {
  ForcedResponseOptions o;
  o.transient_s = 4.0;
  o.record_s = 26.0;  // the "30 s" run: 4 s + 26 s rounded up to 28 s (whole 4 s load periods)
  o.time_step_s = h;
  const ForcedResponse r = forcedResponse(c.model, c.regime, c.loads, o);
  std::array<double, kDriveOutputs> rms{};
  for (int k = 0; k < kDriveOutputs; ++k) rms[k] = r.channels[k].rms;
  return rms;
}

TEST(ForcedStep, DefaultStepConvergesAtFourthOrderWithinTheStatedAccuracy) {
  constexpr double kStepAccuracyRel = 1e-3;   // the 0.1 % on every output's RMS
  constexpr double kFormerDefaultStep_s = 5e-5;
  // RK4 is fourth order; the loads are smooth line sums sampled exactly on the stage times.
  // 3.5 leaves room below the measured 3.9-4.7 (the h/4 errors are down to 1e-12 relative).
  constexpr double kMinObservedOrder = 3.5;
  const AdhesionLimitCase c = adhesionLimitCase();
  const double h = ForcedResponseOptions{}.time_step_s;
  const auto r1 = rmsAtStep(c, h), r2 = rmsAtStep(c, h / 2), r4 = rmsAtStep(c, h / 4), r8 = rmsAtStep(c, h / 8);
  const auto former = rmsAtStep(c, kFormerDefaultStep_s);
  const auto precision = std::cout.precision(3);
  for (int k = 0; k < kDriveOutputs; ++k) {
    const double order = std::log2(std::abs(r1[k] - r2[k]) / std::abs(r2[k] - r4[k]));
    const double error = std::abs(r1[k] - r8[k]) / r8[k];
    std::cout << kDriveOutputNames[k] << ": RMS " << r8[k] << ", error at h = " << h << " s: " << error
              << " (h/2: " << std::abs(r2[k] - r8[k]) / r8[k] << ", h/4: " << std::abs(r4[k] - r8[k]) / r8[k]
              << "), observed order " << order << "\n";
    EXPECT_LT(error, kStepAccuracyRel) << kDriveOutputNames[k];
    EXPECT_LT(std::abs(r1[k] - former[k]) / former[k], kStepAccuracyRel) << kDriveOutputNames[k];
    EXPECT_GT(order, kMinObservedOrder) << kDriveOutputNames[k];
  }
  std::cout.precision(precision);
}

TEST(ForcedStep, FastRightHandSideEqualsTheTemplateOne) {
  // The factored creep force and the template one round differently: a few ulp of each term.
  constexpr double kRoundOffRel = 1e-12;
  const AdhesionLimitCase c = adhesionLimitCase();
  const DriveModel& m = c.model;
  DriveModel::State<double> y = c.regime.state;
  for (int i = 0; i < DriveModel::kStates; ++i) y[i] += 1e-3 * (1.0 + std::abs(y[i])) * (i % 2 == 0 ? 1.0 : -1.0);
  for (const double q1 : {0.8 * m.staticLoad(), m.staticLoad(), 1.3 * m.staticLoad()}) {
    const double q2 = 0.9 * q1;
    DriveModel::Outputs<double> fast{};
    const auto dy_fast = m.derivative(y, m.creep().loadTerms(q1), m.creep().loadTerms(q2), &fast);
    const auto dy = m.derivative<double>(y, q1, q2);
    const auto z = m.outputs<double>(y, q1, q2);
    for (int i = 0; i < DriveModel::kStates; ++i) EXPECT_NEAR(dy_fast[i], dy[i], kRoundOffRel * (1.0 + std::abs(dy[i]))) << i;
    EXPECT_NEAR(fast.traction_force_n, z.traction_force_n, kRoundOffRel * std::abs(z.traction_force_n));
    EXPECT_NEAR(fast.motor_torque_wheelset, z.motor_torque_wheelset, kRoundOffRel * std::abs(z.motor_torque_wheelset));
    EXPECT_NEAR(fast.friction1_n, z.friction1_n, kRoundOffRel * std::abs(z.friction1_n));
    EXPECT_NEAR(fast.friction2_n, z.friction2_n, kRoundOffRel * std::abs(z.friction2_n));
    EXPECT_NEAR(fast.coupling_torque_wheelset, z.coupling_torque_wheelset, kRoundOffRel * std::abs(z.coupling_torque_wheelset));
  }
  // Lost contact: no creep force on that wheel, as in the template route.
  DriveModel::Outputs<double> lost{};
  m.derivative(y, m.creep().loadTerms(-1.0), m.creep().loadTerms(m.staticLoad()), &lost);
  EXPECT_EQ(lost.friction1_n, 0.0);
}

}  // namespace
}  // namespace wheelset
