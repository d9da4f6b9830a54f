// Checked convergence: the bracketed root finder reaches its tolerance or says it did not; the
// adhesion limit is located to round-off (dF/ds = 0), and the reference case's two defining
// conditions hold to the stated tolerances, each checked by its own equation.

#include <gtest/gtest.h>

#include <cmath>

#include "wheelset/numerics/dual.hpp"
#include "wheelset/numerics/extremum.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/scalar_root.hpp"
#include "wheelset/drive/stationary_regime.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

TEST(BracketedRoot, ReachesTheToleranceOnASmoothRoot) {
  constexpr double kTol = 1e-14;  // absolute, a few ulp of sqrt(2)
  int calls = 0;
  const double x = bracketedRoot([&](double v) { ++calls; return v * v - 2.0; }, 0.0, 4.0, kTol, "sqrt 2");
  EXPECT_NEAR(x, std::sqrt(2.0), kTol);
  // Illinois is superlinear: far fewer calls than the ~50 of a bisection to 1e-14.
  constexpr int kMaxCallsSuperlinear = 20;
  EXPECT_LT(calls, kMaxCallsSuperlinear);
}

TEST(BracketedRoot, ReportsNonConvergenceInsteadOfReturningAnUnconvergedValue) {
  // Three iterations cannot shrink [0, 4] to 1e-14.
  EXPECT_THROW(bracketedRoot([](double v) { return v * v - 2.0; }, 0.0, 4.0, 1e-14, "sqrt 2", 3), ConvergenceError);
  try {
    bracketedRoot([](double v) { return v * v - 2.0; }, 0.0, 4.0, 1e-14, "sqrt 2", 3);
  } catch (const ConvergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("sqrt 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3 iterations"), std::string::npos) << e.what();
  }
}

TEST(BracketedRoot, EndsWithoutASignChangeAndNonFiniteValuesAreNumericalFailuresNotInvalidInput) {
  // Valid arguments the method cannot solve: a NumericalError naming what was solved for.
  try {
    bracketedRoot([](double v) { return v * v + 1.0; }, -1.0, 1.0, 1e-12, "no root");
    FAIL();
  } catch (const ValidationError& e) {
    FAIL() << "a numerical failure reported as invalid input: " << e.what();
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.failed(), "no root");
    EXPECT_NE(e.why().find("no sign change"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(kNumericalErrorPrefix, 0), 0u) << e.what();
  }
  EXPECT_THROW(bracketedRoot([](double v) { return v > 0.5 ? NAN : v - 0.7; }, 0.0, 1.0, 1e-12, "nan"),
               NumericalError);
  // The bracket itself is the caller's argument: still a ValidationError.
  EXPECT_THROW(bracketedRoot([](double v) { return v; }, 1.0, -1.0, 1e-12, "reversed"), ValidationError);
}

TEST(BracketedRoot, NonConvergenceIsANumericalErrorCarryingItsToleranceAndIterations) {
  constexpr double kTol = 1e-14;
  constexpr int kIterations = 3;  // too few to shrink [0, 4] to kTol
  try {
    bracketedRoot([](double v) { return v * v - 2.0; }, 0.0, 4.0, kTol, "sqrt 2", kIterations);
    FAIL();
  } catch (const NumericalError& e) {
    ASSERT_NE(dynamic_cast<const ConvergenceError*>(&e), nullptr) << e.what();
    ASSERT_TRUE(e.tolerance().has_value());
    EXPECT_EQ(*e.tolerance(), kTol);
    ASSERT_TRUE(e.iterations().has_value());
    EXPECT_EQ(*e.iterations(), kIterations);
  }
}

TEST(NumericalError, AContextAddedOnTheWayUpIsKeptByARethrowAndTheFirstOneWins) {
  try {
    try {
      requireFiniteResult("RMS", NAN, "of the response");
    } catch (NumericalError& e) {
      e.addContext("at 20 m/s");
      e.addContext("at another point");  // an outer layer does not overwrite the inner one
      throw;
    }
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.context(), "at 20 m/s");
    EXPECT_NE(std::string(e.what()).find("RMS of the response = nan"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(at 20 m/s)"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(requireFiniteResult("RMS", 1.0, "of the response"));
}

TEST(Extremum, AnUnreachableToleranceIsRejectedNotLoopedOn) {
  // 1e-20 is below the round-off of an abscissa near 1: it could never be met.
  EXPECT_THROW(locateExtremum([](double x) { return -(x - 1) * (x - 1); }, 0.5, 2.0, true, 50, 1e-20),
               ValidationError);
}

TEST(AdhesionLimit, IsLocatedWhereTheExactSlopeVanishes) {
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  const auto adh = m.creep().requireAdhesionLimit(m.speed(), m.staticLoad());
  ASSERT_TRUE(adh.found);
  auto slope = [&](double s) {
    return m.creep().force(Dual<1>::variable(s, 0), m.speed(), Dual<1>(m.staticLoad())).d[0];
  };
  // Relative to Kalker's slope: a few ulp of the creepage times the curvature of F there.
  constexpr double kSlopeRelTol = 1e-11;
  EXPECT_LT(std::abs(slope(adh.creepage)), kSlopeRelTol * m.creep().kalkerSlope(m.staticLoad()));
  // A maximum: F falls on both sides.
  constexpr double kStep = 1e-4;  // relative creepage step, well outside round-off
  EXPECT_GT(adh.force_n, m.creep().force(adh.creepage * (1 + kStep), m.speed(), m.staticLoad()));
  EXPECT_GT(adh.force_n, m.creep().force(adh.creepage * (1 - kStep), m.speed(), m.staticLoad()));
}

TEST(AdhesionLimit, ReferenceStaticFrictionSatisfiesBothDefiningConditions) {
  const DriveModel base = DriveModel::reference(RailCondition::kDry);
  const double mu = staticFrictionForNominalAdhesionLimit(base);
  const DriveModel m = base.withStaticFriction(mu);
  const double v_ideal = m.nominalRotorSpeed() * m.wheelRadius() / m.gearRatio();
  // Condition 1, the speed: the rotor at its nominal speed with the adhesion-limit creepage.
  // Solved independently here by bisection on v (not the library's fixed point).
  double lo = 0.5 * v_ideal, hi = v_ideal;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    const double s = m.creep().requireAdhesionLimit(mid, m.staticLoad()).creepage;
    (mid * (1 + s) < v_ideal ? lo : hi) = mid;
  }
  const double v = 0.5 * (lo + hi);
  // Condition 2, the torque: the adhesion limit there carries the nominal wheelset torque.
  const double torque = 2 * m.wheelRadius() * m.creep().requireAdhesionLimit(v, m.staticLoad()).force_n;
  const double cn = m.motor().parameters().nominal_wheelset_torque_nm;
  // mu_s located to 1e-12 absolute; F_max ~ mu_s Q, so the torque matches to ~1e-11 relative.
  constexpr double kTorqueRelTol = 1e-10;
  EXPECT_NEAR(torque / cn, 1.0, kTorqueRelTol);
}

TEST(AdhesionLimit, NominalTorqueSpeedIsTheFixedPointItClaims) {
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  const NominalTorquePoint p = nominalTorqueSpeed(m);
  ASSERT_TRUE(p.achievable);
  const double v_ideal = m.nominalRotorSpeed() * m.wheelRadius() / m.gearRatio();
  constexpr double kSpeedRelTol = 1e-12;  // the fixed point's stated 1e-13 plus the creepage root's round-off
  EXPECT_NEAR(p.speed_m_s * (1 + p.creepage) / v_ideal, 1.0, kSpeedRelTol);
  constexpr double kTorqueRelTol = 1e-12;  // creepage to a few ulp on a slope of G a b c11
  const double torque = 2 * m.wheelRadius() * m.creep().force(p.creepage, p.speed_m_s, m.staticLoad());
  EXPECT_NEAR(torque / m.motor().parameters().nominal_wheelset_torque_nm, 1.0, kTorqueRelTol);
}

}  // namespace
}  // namespace wheelset
