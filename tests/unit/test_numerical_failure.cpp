// Numerical failures are not invalid input (issue 15). A case whose inputs are all valid but
// which the model cannot solve throws NumericalError saying what failed and where, with the
// operating point as its context; a case outside the model's domain (no stationary regime)
// names the case field that placed it there; and the library's own field names (lines.df,
// time.sample_rate, drive.speed) never reach the user for inputs the user gave.

#include <gtest/gtest.h>

#include <string>

#include "rejected_field.hpp"
#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_evaluation.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

// At this speed (speed operating point, mu_s 0.55) the linearised drive's first torsion mode
// is overdamped: its eigenvalues are real, so the torsion frequency does not exist. 19 m/s
// has it; at 21 m/s the rotor would turn above synchronous speed (no driving regime).
constexpr double kOverdampedTorsionSpeed_m_s = 19.8333;
constexpr double kOscillatoryTorsionSpeed_m_s = 19.0;
constexpr double kAboveSynchronousSpeed_m_s = 21.0;

AnalysisCase atSpeed(double v) {
  AnalysisCase c;
  c.operating_point = OperatingPointKind::kSpeed;
  c.speed_m_s = v;
  return c;
}

// The NumericalError f throws; fails the test when it throws another error or none.
template <class F>
NumericalError numericalErrorOf(F&& f) {
  try {
    f();
  } catch (const ValidationError& e) {
    ADD_FAILURE() << "a numerical failure reported as invalid input: " << e.what();
  } catch (const NumericalError& e) {
    return e;
  }
  ADD_FAILURE() << "no NumericalError";
  return NumericalError("", "");
}

TEST(NumericalFailure, AMissingOscillatoryModeIsANumericalErrorCarryingTheOperatingPoint) {
  CaseEvaluator evaluator;
  const NumericalError e = numericalErrorOf(
      [&] { evaluator.evaluate(atSpeed(kOverdampedTorsionSpeed_m_s), {CaseOutput::kTorsionFrequency}); });
  EXPECT_EQ(e.failed(), "torsion_frequency_hz");
  EXPECT_NE(e.why().find("no oscillatory torsion 1 mode"), std::string::npos) << e.what();
  EXPECT_NE(e.context().find("19.8333 m/s"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).rfind(kNumericalErrorPrefix, 0), 0u) << e.what();
  // The same case's other outputs, and the frequency at another speed, evaluate.
  EXPECT_NO_THROW(evaluator.evaluate(atSpeed(kOverdampedTorsionSpeed_m_s), {CaseOutput::kStabilityMargin}));
  EXPECT_NO_THROW(evaluator.evaluate(atSpeed(kOscillatoryTorsionSpeed_m_s), {CaseOutput::kTorsionFrequency}));
}

TEST(NumericalFailure, ANonFiniteTimeDomainRmsIsANumericalErrorNamingTheIntegratorStep) {
  // k_y = 1e30 N/m is a valid stiffness, but the explicit RK4 step cannot follow the guidance
  // mode it makes: the time-domain RMS comes out NaN (it used to be "Invalid input. ... = nan").
  AnalysisCase c;
  c.guidance_stiffness_n_m = 1e30;
  c.line_spacing_hz = 0.5;  // a 2 s load period: a short integration
  c.duration_s = 3;
  c.transient_s = 1;
  CaseEvaluator evaluator;
  const NumericalError e = numericalErrorOf([&] { evaluator.evaluate(c, {CaseOutput::kTractionForceRmsTime}); });
  EXPECT_NE(e.failed().find("RMS of the time-domain response (RK4, fixed step"), std::string::npos) << e.what();
  EXPECT_NE(e.why().find("nan"), std::string::npos) << e.what();
  EXPECT_NE(e.context().find("adhesion-limit"), std::string::npos) << e.what();
}

TEST(OutsideDomain, AnOperatingPointWithoutARegimeNamesTheCaseFieldThatPlacedIt) {
  CaseEvaluator evaluator;
  try {
    evaluator.evaluate(atSpeed(kAboveSynchronousSpeed_m_s), {CaseOutput::kStabilityMargin});
    FAIL() << "accepted a speed above synchronism";
  } catch (const ValidationError& e) {
    EXPECT_TRUE(e.outsideDomain()) << e.what();
    EXPECT_EQ(e.field(), "case.speed_m_s") << e.what();  // was "drive.speed"
  }
  AnalysisCase k;
  k.operating_point = OperatingPointKind::kCreepageRatio;
  k.creepage_ratio = 50;  // beyond the motor's breakdown torque
  try {
    evaluator.evaluate(k, {CaseOutput::kStabilityMargin});
    FAIL() << "accepted an unreachable creepage ratio";
  } catch (const ValidationError& e) {
    EXPECT_TRUE(e.outsideDomain()) << e.what();
    EXPECT_EQ(e.field(), "case.creepage_ratio") << e.what();  // was "creepage_ratio"
  }
}

TEST(TypedNames, AMaxFrequencyBeyondTheLineLimitIsNamedAsTheCaseField) {
  AnalysisCase c;
  c.max_frequency_hz = 1e12;
  EXPECT_EQ(rejectedField([&] { c.validate(); }), "case.max_frequency_hz");  // was lines.df at evaluation
  c.max_frequency_hz = LineGrid::kMaxLines * c.line_spacing_hz;  // the limit itself is allowed
  EXPECT_EQ(rejectedField([&] { c.validate(); }), "");
}

TEST(TypedNames, TheForcesTimeGridIsNamedByItsOptions) {
  const AnalysisCase c;
  auto forcesWith = [&](const std::string& name, const std::string& value) {
    return rejectedField([&] { runAnalysis(AnalysisKind::kForces, c, AnalysisOptions({{name, value}}, "options.")); });
  };
  EXPECT_EQ(forcesWith("sample-rate", "0"), "options.sample-rate");    // was time.sample_rate
  EXPECT_EQ(forcesWith("sample-rate", "1500"), "options.sample-rate");  // below 2 x 1000 Hz lines
  EXPECT_EQ(forcesWith("duration", "1e9"), "options.duration");         // beyond 1e8 samples
}

TEST(TypedNames, FrequencyGridsAreNamedByTheirOptions) {
  const AnalysisCase c;
  auto receptanceWith = [&](const std::string& name, const std::string& value) {
    return rejectedField(
        [&] { runAnalysis(AnalysisKind::kReceptance, c, AnalysisOptions({{name, value}}, "options.")); });
  };
  EXPECT_EQ(receptanceWith("fmax", "1e6"), "options.fmax");  // above the axle models' range; was frequency_grid.max
  EXPECT_EQ(receptanceWith("fmin", "-1"), "options.fmin");   // was f_min
}

TEST(TypedNames, AStatorResistanceTheCircuitCannotCarryIsNamedAsTheCaseField) {
  AnalysisCase c;
  c.motor = MotorModel::kCircuit;
  c.stator_resistance_ratio = 5;  // the breakdown torque falls below the nominal torque
  CaseEvaluator evaluator;
  EXPECT_EQ(rejectedField([&] { evaluator.evaluate(c, {CaseOutput::kStabilityMargin}); }),
            "case.stator_resistance_ratio");  // was motor.circuit
}

TEST(TypedNames, HopfDegreesAreNamedByTheCallersField) {
  EXPECT_EQ(rejectedField([] { requireHopfDegrees({0.5, 0.1}, "request.options.degrees"); }),
            "request.options.degrees[1]");
  EXPECT_EQ(rejectedField([] { requireHopfDegrees({0.1, 1.5}, "--degrees"); }), "--degrees[1]");
  EXPECT_EQ(rejectedField([] { requireHopfDegrees({0.0, 0.01, 0.02}); }), "");
}

}  // namespace
}  // namespace wheelset
