// Live progress (numerics/progress.hpp): nothing is built without a listener, the scope throttles
// all but the first and the final report, scopes nest, and the start-up reports its speed gained
// towards the target, ending with the stop it came to.

#include <gtest/gtest.h>

#include <thread>

#include "converter_case.hpp"
#include "wheelset/drive/start_up.hpp"
#include "wheelset/numerics/progress.hpp"

namespace wheelset {
namespace {

TEST(Progress, WithoutAScopeNothingIsReportedNorBuilt) {
  EXPECT_FALSE(progressWanted());
  bool built = false;
  reportProgress(1, 2, [&] {
    built = true;
    return std::string("x");
  });
  EXPECT_FALSE(built);
}

TEST(Progress, TheScopeThrottlesAllButTheFirstAndTheFinalReport) {
  std::vector<Progress> seen;
  {
    const ProgressScope scope([&](const Progress& p) { seen.push_back(p); }, /*min_interval_s=*/3600);
    EXPECT_TRUE(progressWanted());
    for (int k = 0; k < 10; ++k) reportProgress(k, 10, [k] { return std::to_string(k); });
    reportProgress(10, 10, [] { return std::string("done"); });
  }
  EXPECT_FALSE(progressWanted());
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].message, "0");
  EXPECT_EQ(seen[1].message, "done");
}

TEST(Progress, AnInnerScopeHidesTheOuterOneUntilItEnds) {
  int outer = 0, inner = 0;
  const ProgressScope a([&](const Progress&) { ++outer; }, 0);
  {
    const ProgressScope b([&](const Progress&) { ++inner; }, 0);
    reportProgress(1, 2, {});
  }
  reportProgress(1, 2, {});
  EXPECT_EQ(inner, 1);
  EXPECT_EQ(outer, 1);
}

TEST(Progress, TheStartUpReportsSpeedGainedAndEndsWithItsStop) {
  const ConverterCase k(wetConverterCase());
  StartUpOptions o;
  o.rough_rails = false;
  o.target_speed_m_s = 3.0;
  std::vector<Progress> seen;
  {
    const ProgressScope scope([&](const Progress& p) { seen.push_back(p); }, /*min_interval_s=*/0);
    (void)startUp(k.base, k.motor, k.demand(1.0), k.control(), k.harmonics(), k.train(), {}, o);
  }
  ASSERT_GE(seen.size(), 3u);
  for (std::size_t i = 1; i + 1 < seen.size(); ++i) {
    EXPECT_GE(seen[i].done, seen[i - 1].done) << i;  // the train only accelerates here
    EXPECT_LE(seen[i].done, seen[i].total) << i;
    EXPECT_DOUBLE_EQ(seen[i].total, o.target_speed_m_s - o.start_speed_m_s);
  }
  EXPECT_EQ(seen.back().done, seen.back().total);
  EXPECT_NE(seen.back().message.find("target-reached"), std::string::npos) << seen.back().message;
}

}  // namespace
}  // namespace wheelset
