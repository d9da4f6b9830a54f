// The traction motor on the converter (MODEL.md §5b, supply_motor.hpp): at its nominal supply it
// is today's motor (Kloss, or the case's circuit), with R1 = 0 and U/f constant the Kloss curve
// shifts along the speed axis (breakdown torque and slip frequency fixed), with R1 > 0 the
// breakdown falls at low f1 as the closed form says and the boost lifts it, field weakening above
// the base frequency, the slip-frequency controller's inverse, and its input rules.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "rejected_field.hpp"
#include "wheelset/case/analyses.hpp"
#include "wheelset/case/case_models.hpp"
#include "wheelset/drive/supply_motor.hpp"
#include "wheelset/numerics/extremum.hpp"

namespace wheelset {
namespace {

using std::numbers::pi;

constexpr double kRoundOffRelTol = 1e-12;     // closed-form identities evaluated in double
// Golden section on a smooth maximum: the torque near it differs from the peak by ~(ds)^2, so its
// value is found to round-off but its abscissa only to ~sqrt(eps) relative.
constexpr double kNumericPeakTorqueRelTol = 1e-10;
constexpr double kNumericPeakSlipRelTol = 1e-6;
constexpr double kPeakSearchSlipTol = 1e-12;  // golden-section stop, in slip (far below the above)
constexpr int kPeakScanPoints = 2000;         // log scan of slip 1e-5..1: one maximum, well separated
// sqrt(C_k^2 - C^2) at C = C_k turns a round-off difference eps between the two C_k into sqrt(eps).
constexpr double kAtBreakdownRelTol = 1e-7;
constexpr double kNominalRatioTolerance = 1e-9;  // f_b in the set is f_n printed to 15 digits

// Thesis Fig. 47's supply frequencies (§6.2) and the nominal one.
constexpr double kFig47Frequencies_hz[] = {25.0, 45.0, 48.0, 50.0};

AnalysisCase circuitCase(double r1_over_x) {
  AnalysisCase c;
  c.motor = MotorModel::kCircuit;
  c.stator_resistance_ratio = r1_over_x;
  return c;
}

SupplyMotor referenceMotor(double r1_over_x = 0.0, double boost = 0.0) {
  AnalysisCase c = circuitCase(r1_over_x);
  c.overrides["motor.voltage_boost"] = boost;
  return caseSupplyMotor(c, parameterTable(c));
}

double omegaAtSlip(const SupplyMotor& m, double slip, double f1_hz) {
  return (1.0 - slip) * 2 * pi * f1_hz / m.polePairs();
}

struct NumericPeak {
  double slip, torque_nm;
};
// The motoring maximum of torque() over slip in (0, 1], searched numerically.
NumericPeak numericBreakdown(const SupplyMotor& m, double f1_hz, double u1_v) {
  const auto torque_at = [&](double s) { return m.torque(omegaAtSlip(m, s, f1_hz), f1_hz, u1_v); };
  const double s = locateExtremum(torque_at, 1e-5, 1.0, /*find_max=*/true, kPeakScanPoints, kPeakSearchSlipTol);
  return {s, torque_at(s)};
}

TEST(SupplyMotor, AtTheNominalSupplyWithoutStatorResistanceItIsTheKlossMotor) {
  const AnalysisCase c = circuitCase(0.0);
  const ParameterTable t = parameterTable(c);
  const KlossMotor kloss(MotorParameters::fromTable(t));
  const SupplyMotor m = caseSupplyMotor(c, t);
  const double fn = m.nominalSupplyFrequency(), un = m.voltage(fn);
  EXPECT_NEAR(fn, kloss.synchronousSpeed() * m.polePairs() / (2 * pi), kRoundOffRelTol * fn);
  // The set's base frequency is the nominal supply (V_n ends the constant-torque range).
  EXPECT_NEAR(m.supply().base_frequency_hz / fn, 1.0, kNominalRatioTolerance);
  for (int k = 0; k <= 240; ++k) {
    const double w = kloss.synchronousSpeed() * k / 200.0;  // standstill .. 1.2 x synchronous
    EXPECT_NEAR(m.torque(w, fn, un), kloss.torque(w), kRoundOffRelTol * kloss.breakdownTorque()) << "Omega " << w;
  }
}

TEST(SupplyMotor, AtTheNominalSupplyItIsTheCasesCircuitMotor) {
  for (double ratio : {0.05, 0.2, 0.5}) {
    const AnalysisCase c = circuitCase(ratio);
    const ParameterTable t = parameterTable(c);
    const DriveModel drive = caseDriveBase(c, t, caseWheelset(c, t));
    ASSERT_TRUE(drive.usesEquivalentCircuit());
    const SupplyMotor m = caseSupplyMotor(c, t);
    EXPECT_NEAR(m.statorResistance() / (2 * pi * m.nominalSupplyFrequency() * m.leakageInductance()), ratio,
                kRoundOffRelTol);
    const double fn = m.nominalSupplyFrequency(), un = m.voltage(fn);
    const double scale = m.breakdown(fn, un).torque_nm;
    for (int k = 0; k <= 240; ++k) {
      const double w = drive.synchronousSpeed() * k / 200.0;
      EXPECT_NEAR(m.torque(w, fn, un), drive.motorTorque(w), kRoundOffRelTol * scale) << "R1/X " << ratio << " Omega " << w;
    }
  }
}

TEST(SupplyMotor, WithoutStatorResistanceAndConstantUOverFTheBreakdownDoesNotMove) {
  const SupplyMotor m = referenceMotor();
  const double fn = m.nominalSupplyFrequency();
  const SupplyMotor::Breakdown nominal = m.breakdown(fn, m.voltage(fn));
  EXPECT_NEAR(nominal.slip_frequency_hz, m.rotorResistance() / (2 * pi * m.leakageInductance()),
              kRoundOffRelTol * nominal.slip_frequency_hz);
  for (double f1 : {kFig47Frequencies_hz[0], kFig47Frequencies_hz[1], kFig47Frequencies_hz[2], kFig47Frequencies_hz[3], fn}) {
    const double u1 = m.voltage(f1);
    EXPECT_NEAR(u1 / f1, m.voltage(fn) / fn, kRoundOffRelTol * u1 / f1) << f1 << " Hz";
    const SupplyMotor::Breakdown b = m.breakdown(f1, u1);
    EXPECT_NEAR(b.torque_nm, nominal.torque_nm, kRoundOffRelTol * nominal.torque_nm) << f1 << " Hz";
    EXPECT_NEAR(b.slip_frequency_hz, nominal.slip_frequency_hz, kRoundOffRelTol * nominal.slip_frequency_hz) << f1 << " Hz";
    EXPECT_NEAR(b.rotor_speed_rad_s, omegaAtSlip(m, b.slip, f1), kRoundOffRelTol * b.rotor_speed_rad_s);
    // The closed form is the maximum of torque().
    const NumericPeak peak = numericBreakdown(m, f1, u1);
    EXPECT_NEAR(peak.torque_nm, b.torque_nm, kNumericPeakTorqueRelTol * b.torque_nm) << f1 << " Hz";
    EXPECT_NEAR(peak.slip, b.slip, kNumericPeakSlipRelTol * b.slip) << f1 << " Hz";
    EXPECT_NEAR(m.torque(b.rotor_speed_rad_s, f1, u1), b.torque_nm, kRoundOffRelTol * b.torque_nm) << f1 << " Hz";
  }
}

TEST(SupplyMotor, StatorResistanceLowersTheBreakdownAtLowFrequencyAsTheClosedFormSays) {
  const SupplyMotor m = referenceMotor(0.2);
  const int p = m.polePairs();
  const double r1 = m.statorResistance();
  ASSERT_GT(r1, 0.0);
  double previous = 0;
  for (double f1 : {kFig47Frequencies_hz[0], kFig47Frequencies_hz[1], kFig47Frequencies_hz[2], kFig47Frequencies_hz[3],
                    m.nominalSupplyFrequency()}) {
    const double u1 = m.voltage(f1), w1 = 2 * pi * f1, x = w1 * m.leakageInductance();
    const double closed = 3.0 * p * u1 * u1 / (2.0 * w1 * (r1 + std::sqrt(r1 * r1 + x * x)));
    const SupplyMotor::Breakdown b = m.breakdown(f1, u1);
    EXPECT_NEAR(b.torque_nm, closed, kRoundOffRelTol * closed) << f1 << " Hz";
    EXPECT_NEAR(b.slip, m.rotorResistance() / std::sqrt(r1 * r1 + x * x), kRoundOffRelTol * b.slip) << f1 << " Hz";
    const NumericPeak peak = numericBreakdown(m, f1, u1);
    EXPECT_NEAR(peak.torque_nm, closed, kNumericPeakTorqueRelTol * closed) << f1 << " Hz";
    EXPECT_NEAR(peak.slip, b.slip, kNumericPeakSlipRelTol * b.slip) << f1 << " Hz";
    EXPECT_GT(b.torque_nm, previous) << f1 << " Hz: the breakdown rises with f1 towards the nominal";
    previous = b.torque_nm;
  }
  // The boost raises the low-frequency voltage and so the breakdown torque (the nominal motor
  // stays calibrated: at f_n the boost changes nothing).
  const SupplyMotor boosted = referenceMotor(0.2, 0.05);
  for (double f1 : kFig47Frequencies_hz) {
    EXPECT_GT(boosted.voltage(f1), m.voltage(f1)) << f1 << " Hz";
    EXPECT_GT(boosted.breakdown(f1, boosted.voltage(f1)).torque_nm, m.breakdown(f1, m.voltage(f1)).torque_nm) << f1 << " Hz";
  }
  const double fn = m.nominalSupplyFrequency();
  EXPECT_NEAR(boosted.breakdown(fn, boosted.voltage(fn)).torque_nm, m.breakdown(fn, m.voltage(fn)).torque_nm,
              kRoundOffRelTol * m.breakdown(fn, m.voltage(fn)).torque_nm);
}

TEST(SupplyMotor, AboveTheBaseFrequencyTheBreakdownFallsAsOneOverFSquared) {
  const SupplyMotor m = referenceMotor();
  const double fb = m.supply().base_frequency_hz;
  const double ref = m.breakdown(fb, m.voltage(fb)).torque_nm;
  for (double ratio : {1.1, 1.5, 2.0, 3.0}) {
    const double f1 = ratio * fb;
    EXPECT_EQ(m.voltage(f1), m.supply().base_phase_voltage_v) << f1 << " Hz";
    EXPECT_NEAR(m.breakdown(f1, m.voltage(f1)).torque_nm * ratio * ratio, ref, kRoundOffRelTol * ref) << f1 << " Hz";
    EXPECT_NEAR(m.controllerBreakdownTorque(f1) * ratio * ratio, ref, kRoundOffRelTol * ref) << f1 << " Hz";
  }
}

TEST(SupplyMotor, SlipFrequencyForInvertsTheTorqueUpToTheBreakdown) {
  const SupplyMotor m = referenceMotor();
  const double fb = m.supply().base_frequency_hz;
  for (double f1 : {kFig47Frequencies_hz[0], kFig47Frequencies_hz[3], fb, 1.5 * fb, 2.5 * fb}) {
    const double u1 = m.voltage(f1);
    const SupplyMotor::Breakdown b = m.breakdown(f1, u1);
    EXPECT_NEAR(m.controllerBreakdownTorque(f1), b.torque_nm, kRoundOffRelTol * b.torque_nm) << f1 << " Hz";
    for (double fraction : {1e-6, 0.1, 0.4, 0.8, 0.99}) {
      const double demand = fraction * b.torque_nm;
      const double f2 = m.slipFrequencyFor(demand, f1);
      EXPECT_GT(f2, 0.0);
      EXPECT_LT(f2, b.slip_frequency_hz);  // the stable branch
      const double w = 2 * pi * (f1 - f2) / m.polePairs();
      EXPECT_NEAR(m.torque(w, f1, u1), demand, kRoundOffRelTol * b.torque_nm) << f1 << " Hz, " << fraction << " C_k";
      EXPECT_EQ(m.slipFrequencyFor(-demand, f1), -f2) << "odd in the torque";
    }
    // At C = C_k the stable root meets the breakdown through sqrt(C_k^2 - C^2): continuous there.
    EXPECT_NEAR(m.slipFrequencyFor(b.torque_nm, f1), b.slip_frequency_hz, kAtBreakdownRelTol * b.slip_frequency_hz);
    for (double fraction : {1.0 + 1e-9, 1.5, 10.0}) {
      EXPECT_NEAR(m.slipFrequencyFor(fraction * b.torque_nm, f1), b.slip_frequency_hz,
                  kRoundOffRelTol * b.slip_frequency_hz) << "bounded at the breakdown";
      EXPECT_NEAR(m.slipFrequencyFor(-fraction * b.torque_nm, f1), -b.slip_frequency_hz,
                  kRoundOffRelTol * b.slip_frequency_hz);
    }
    EXPECT_EQ(m.slipFrequencyFor(0.0, f1), 0.0);
  }
}

TEST(SupplyMotor, ControlledFrequencyIsRotorFrequencyPlusSlipFrequency) {
  const SupplyMotor m = referenceMotor();
  const int p = m.polePairs();
  const double fb = m.supply().base_frequency_hz;
  const double ck = m.controllerBreakdownTorque(fb);
  for (double rotor_hz : {1.0, 20.0, 0.9 * fb, 1.3 * fb, 2.5 * fb}) {  // electrical rotor frequency p Omega / 2 pi
    const double w = 2 * pi * rotor_hz / p;
    for (double demand : {0.3 * ck, 0.9 * ck, -0.3 * ck}) {
      const double f1 = m.controlledFrequency(demand, w);
      EXPECT_NEAR(f1, p * w / (2 * pi) + m.slipFrequencyFor(demand, f1), kRoundOffRelTol * f1)
          << rotor_hz << " Hz, C " << demand;
      // Below the base frequency (boost 0, R1 = 0) the motor then develops the demand itself.
      if (f1 <= fb && std::abs(demand) < m.controllerBreakdownTorque(f1)) {
        EXPECT_NEAR(m.torque(w, f1, m.voltage(f1)), demand, kRoundOffRelTol * ck) << rotor_hz << " Hz, C " << demand;
      }
    }
  }
}

TEST(SupplyMotor, BadInputsNameTheirField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto withSupply = [](auto change) {
    SupplyParameters s;
    change(s);
    s.validate();
  };
  EXPECT_EQ(rejectedField([&] { withSupply([](SupplyParameters& s) { s.pole_pairs = 0; }); }), "motor.pole_pairs");
  EXPECT_EQ(rejectedField([&] { withSupply([](SupplyParameters& s) { s.voltage_boost = 1.0; }); }), "motor.voltage_boost");
  EXPECT_EQ(rejectedField([&] { withSupply([&](SupplyParameters& s) { s.voltage_boost = nan; }); }), "motor.voltage_boost");
  EXPECT_EQ(rejectedField([&] { withSupply([](SupplyParameters& s) { s.base_frequency_hz = -50; }); }),
            "motor.base_frequency");
  EXPECT_EQ(rejectedField([&] { withSupply([&](SupplyParameters& s) { s.base_phase_voltage_v = nan; }); }),
            "motor.base_phase_voltage");
  EXPECT_EQ(rejectedField([&] { withSupply([](SupplyParameters& s) { s.stator_resistance_ratio = -0.1; }); }),
            "case.stator_resistance_ratio");
  // Through the parameter set: a fractional pole-pair count, a boost of 1.
  const auto fromOverride = [](const char* key, double v) {
    AnalysisCase c;
    c.overrides[key] = v;
    (void)caseSupplyMotor(c, parameterTable(c));
  };
  EXPECT_EQ(rejectedField([&] { fromOverride("motor.pole_pairs", 2.5); }), "motor.pole_pairs");
  EXPECT_EQ(rejectedField([&] { fromOverride("motor.pole_pairs", 0); }), "motor.pole_pairs");
  EXPECT_EQ(rejectedField([&] { fromOverride("motor.voltage_boost", 1.0); }), "motor.voltage_boost");
  const SupplyMotor m = referenceMotor();
  EXPECT_EQ(rejectedField([&] { (void)m.voltage(-25.0); }), "supply_frequency");
  EXPECT_EQ(rejectedField([&] { (void)m.voltage(nan); }), "supply_frequency");
  EXPECT_EQ(rejectedField([&] { (void)m.atSupply(50.0, nan); }), "supply_voltage");
  EXPECT_EQ(rejectedField([&] { (void)m.breakdown(0.0, 1000.0); }), "supply_frequency");
  EXPECT_EQ(rejectedField([&] { (void)m.slipFrequencyFor(nan, 50.0); }), "torque");
  EXPECT_EQ(rejectedField([&] { (void)m.slipFrequencyFor(100.0, -1.0); }), "supply_frequency");
  EXPECT_EQ(rejectedField([&] { (void)m.controlledFrequency(100.0, nan); }), "rotor_speed");
}

TEST(MotorAnalysis, TheFamilyIsFig47sFrequenciesAndTheNominalFromStandstillPastSynchronism) {
  const AnalysisCase c;
  const AnalysisReport r = runAnalysis(AnalysisKind::kMotor, c, AnalysisOptions({}, "options."));
  const SupplyMotor m = caseSupplyMotor(c, parameterTable(c));
  const double gear = MotorParameters::fromTable(parameterTable(c)).gear_ratio;
  ASSERT_EQ(r.tables.size(), 1u);
  const ReportTable& t = r.tables[0];
  ASSERT_EQ(t.columns.size(), 8u);
  const auto& curves = r.summary["curves"];
  ASSERT_EQ(curves.size(), 5u);
  const int points = r.summary["points_per_curve"].get<int>();
  ASSERT_EQ(t.rows(), 5u * points);
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const double f1 = k < 4 ? kFig47Frequencies_hz[k] : m.nominalSupplyFrequency();
    EXPECT_EQ(curves[k]["supply_frequency_hz"].get<double>(), f1);
    const SupplyMotor::Breakdown b = m.breakdown(f1, m.voltage(f1));
    EXPECT_EQ(curves[k]["breakdown"]["torque_wheelset_nm"].get<double>(), gear * b.torque_nm);
    const std::size_t first = k * points, last = first + points - 1;
    EXPECT_EQ(t.columns[0].values[first], f1);
    EXPECT_EQ(t.columns[2].values[first], 0.0);                     // standstill
    EXPECT_NEAR(t.columns[5].values[last], -b.slip, kRoundOffRelTol);  // generating, to slip -s_k
    EXPECT_LT(t.columns[7].values[last], 0.0);
    EXPECT_NEAR(t.columns[7].values[last], gear * t.columns[6].values[last], kRoundOffRelTol * gear * b.torque_nm);
  }
}

TEST(MotorAnalysis, BadOptionsNameTheOption) {
  const auto run = [](std::map<std::string, std::string> o) {
    (void)runAnalysis(AnalysisKind::kMotor, AnalysisCase{}, AnalysisOptions(std::move(o), "options."));
  };
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", "25,x"}}); }), "options.supply-frequency[1]");
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", "-5"}}); }), "options.supply-frequency[0]");
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", "500"}}); }), "options.supply-frequency[0]");
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", "nan"}}); }), "options.supply-frequency[0]");
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", ""}}); }), "options.supply-frequency");
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", "25,50,"}}); }), "options.supply-frequency");
  const std::string many = "1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21";
  EXPECT_EQ(rejectedField([&] { run({{"supply-frequency", many}}); }), "options.supply-frequency");
  EXPECT_EQ(rejectedField([&] { run({{"points", "2"}}); }), "options.points");
  EXPECT_EQ(rejectedField([&] { run({{"points", "100000"}}); }), "options.points");
}

}  // namespace
}  // namespace wheelset
