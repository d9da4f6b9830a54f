// The validity domain, enforced: running speeds outside the creep and roughness models'
// ranges are rejected naming the field; loss of wheel-rail contact is counted, never NaN;
// Hopf grids must be ordered; the forced response accepts any step up to its limit.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "rejected_field.hpp"
#include "wheelset/drive/adhesion_limit_case.hpp"
#include "wheelset/drive/drive_free_motion.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset {
namespace {

TEST(ValidityDomain, DriveRejectsSpeedsBelowRolling) {
  DriveParameters d = DriveParameters::fromTable(ParameterTable::reference());
  for (double v : {1e-300, 1e-4, 0.5, -1.0, std::nan("")}) {
    d.speed_m_s = v;
    EXPECT_EQ(rejectedField([&] { d.validate(); }), "drive.speed") << v;
  }
  d.speed_m_s = DriveParameters::kMinRunningSpeed_m_s;
  EXPECT_NO_THROW(d.validate());
}

TEST(ValidityDomain, RoughnessSpeedRangeFollowsTheTable) {
  const RoughnessExcitation e = RoughnessExcitation::reference();
  const auto range = e.validSpeedRange();
  // Shortest band 0.8 mm (edge 0.8 mm / 2^(1/6)) at 700 Hz; longest PSD wavelength 50 m at 2 Hz.
  constexpr double kRangeRelTol = 1e-12;  // closed form, round-off only
  EXPECT_NEAR(range.min_m_s / (0.8e-3 * std::pow(2.0, -1.0 / 6.0) * kHighestVerticalFrequency_hz), 1.0, kRangeRelTol);
  EXPECT_NEAR(range.max_m_s / (50.0 * kLowestVerticalFrequency_hz), 1.0, kRangeRelTol);
  const LineGrid grid{0.2, 1000.0};
  for (double v : {1e-4, 0.4, 101.0, 300.0}) EXPECT_EQ(rejectedField([&] { roughnessLines(e, v, grid); }), "speed") << v;
  EXPECT_NO_THROW(roughnessLines(e, 71.4 / 3.6, grid));
  // Inside the range every line of the band of interest is excited (none left at zero).
  const RoughnessLines l = roughnessLines(e, range.max_m_s, grid);
  for (std::size_t n = 0; n < l.frequency_hz.size(); ++n) {
    if (l.frequency_hz[n] >= kLowestVerticalFrequency_hz && l.frequency_hz[n] <= kHighestVerticalFrequency_hz) {
      EXPECT_GT(l.amplitude_m[n], 0.0) << l.frequency_hz[n] << " Hz";
    }
  }
}

TEST(LossOfContact, CreepForceVanishesWithoutContactAndNanPropagates) {
  const DriveModel m = DriveModel::reference(RailCondition::kDry);
  EXPECT_EQ(m.creep().force(0.01, m.speed(), 0.0), 0.0);
  EXPECT_EQ(m.creep().force(0.01, m.speed(), -5e3), 0.0);
  EXPECT_GT(m.creep().force(0.01, m.speed(), 1.0), 0.0);
  EXPECT_TRUE(std::isnan(m.creep().force(0.01, m.speed(), std::nan(""))));
}

TEST(LossOfContact, CountedSamplesAndTheGaussianEstimateAgree) {
  EXPECT_EQ(contactLoss({3.0, 0.0, -1.0, 2.0}).fraction, 0.5);
  EXPECT_EQ(contactLoss({3.0, 0.0, -1.0, 2.0}).min_load_n, -1.0);
  EXPECT_EQ(gaussianContactLossFraction(1e5, 0.0), 0.0);
  // The reference contact forces scaled up until sigma = Q0 / 1.5: the synthesised series
  // (thousands of lines of random phase, nearly Gaussian) loses contact about
  // 0.5 erfc(1.5 / sqrt 2) = 6.7 % of the time.
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.25;
  AdhesionLimitCase c = adhesionLimitCase(ao);
  const double q0 = c.model.staticLoad();
  const double sigma = c.loads.rms(VerticalOutput::kContactForce, 0);
  const double scale = q0 / (1.5 * sigma);
  for (auto& wheel : c.loads.lines[static_cast<int>(VerticalOutput::kContactForce)])
    for (auto& x : wheel) x *= scale;
  const ContactForceSeries q = contactForceSeries(c.loads, q0, TimeGrid{10000.0, 4.0});
  const double expected = gaussianContactLossFraction(q0, c.loads.rms(VerticalOutput::kContactForce, 0));
  // Finite lines with a few dominant resonances make the tail only nearly Gaussian: measured
  // within 1 % for this seed; 10 % still separates the Gaussian from e.g. a sine's tail.
  constexpr double kGaussianTailRelTol = 0.1;
  std::cout << "contact lost " << q.loss[0].fraction << " of the time, Gaussian estimate " << expected << "\n";
  EXPECT_NEAR(q.loss[0].fraction / expected, 1.0, kGaussianTailRelTol);
  EXPECT_LT(q.loss[0].min_load_n, 0.0);
}

TEST(LossOfContact, TimeDomainDriveStaysFiniteAndReportsTheFraction) {
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.5;
  const AdhesionLimitCase c = adhesionLimitCase(ao);
  ForcedResponseOptions fo;
  fo.transient_s = 2.0;
  fo.record_s = 2.0;
  fo.load_scale = 40.0;  // sigma ~ 120 kN against Q0 = 100 kN: contact lost a good part of the time
  const ForcedResponse r = forcedResponse(c.model, c.regime, c.loads, fo);
  for (const auto& ch : r.channels) EXPECT_TRUE(std::isfinite(ch.rms)) << ch.name;
  for (int j = 0; j < 2; ++j) {
    EXPECT_GT(r.contact_loss[j].fraction, 0.05) << j;
    EXPECT_LT(r.contact_loss[j].fraction, 0.5) << j;
    EXPECT_LT(r.contact_loss[j].min_load_n, 0.0) << j;
  }
  // Without a scale-up the reference loads never lose contact.
  fo.load_scale = 1.0;
  const ForcedResponse ok = forcedResponse(c.model, c.regime, c.loads, fo);
  EXPECT_EQ(ok.contact_loss[0].fraction, 0.0);
  EXPECT_EQ(ok.contact_loss[1].fraction, 0.0);
}

TEST(ForcedResponse, AStepThatDoesNotDivideTheLoadPeriodIsRoundedDown) {
  AdhesionLimitOptions ao;
  ao.line_spacing_hz = 0.5;
  const AdhesionLimitCase c = adhesionLimitCase(ao);
  ForcedResponseOptions fo;
  fo.transient_s = 2.0;
  fo.record_s = 2.0;
  fo.time_step_s = 7e-5;  // 2 s / 7e-5 s = 28571.4 steps per load period
  const ForcedResponse r = forcedResponse(c.model, c.regime, c.loads, fo);
  constexpr double kRateRelTol = 1e-12;  // exact arithmetic up to round-off
  EXPECT_NEAR(r.sample_rate_hz / (std::ceil(2.0 / 7e-5) / 2.0), 1.0, kRateRelTol);
  EXPECT_EQ(r.channels[0].series.size(), static_cast<std::size_t>(std::ceil(2.0 / 7e-5)));
}

TEST(Hopf, UnorderedDampingDegreesAreRejected) {
  const DriveModel m = DriveModel::reference(RailCondition::kDry, 0.3);
  FreeMotionOptions o;
  o.duration_s = 2.0;
  EXPECT_EQ(rejectedField([&] { hopfDiagram(m, HopfParameter::kCoupling, {0.5, 0.1, 0.3}, 2.0, o); }),
            "hopf.degrees[1]");
  EXPECT_EQ(rejectedField([&] { hopfDiagram(m, HopfParameter::kCoupling, {0.1, 0.1}, 2.0, o); }), "hopf.degrees[1]");
}

}  // namespace
}  // namespace wheelset
