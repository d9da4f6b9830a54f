// Cooperative cancellation (numerics/cancellation.hpp): a token stops the library's long loops
// at their next check and nothing else. The checks are made deterministic by a probe that counts
// its calls: a loop stopped by it stops at that very check, not at its end.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>

#include "wheelset/drive/adhesion_limit_case.hpp"
#include "counting_probe.hpp"
#include "wheelset/numerics/cancellation.hpp"
#include "wheelset/numerics/integrators.hpp"

namespace wheelset {
namespace {

using test::CountingProbe;

TEST(Cancellation, WithoutATokenNothingStops) {
  EXPECT_EQ(currentCancellation(), nullptr);
  EXPECT_NO_THROW(checkCancelled("test"));
  const CancellationToken t;
  EXPECT_FALSE(t.cancelled());
  const CancellationScope scope(&t);
  EXPECT_NO_THROW(checkCancelled("test"));
}

TEST(Cancellation, ACancelStopsAtTheNextCheckWithItsReason) {
  const CancellationToken t;
  const CancellationScope scope(&t);
  t.cancel("the job was cancelled");
  t.cancel("a later reason");  // the first reason is kept
  try {
    checkCancelled("the test loop");
    FAIL() << "no CancelledError";
  } catch (const CancelledError& e) {
    EXPECT_EQ(e.cause(), CancelCause::kRequested);
    EXPECT_STREQ(e.what(), "the job was cancelled (stopped in the test loop)");
  }
}

TEST(Cancellation, APassedDeadlineStopsAsADeadline) {
  const CancellationToken t;
  t.setDeadline(CancellationToken::Clock::now() - std::chrono::milliseconds(1), "the call's deadline passed");
  EXPECT_TRUE(t.cancelled());
  try {
    t.throwIfCancelled("x");
    FAIL() << "no CancelledError";
  } catch (const CancelledError& e) {
    EXPECT_EQ(e.cause(), CancelCause::kDeadline);
  }
  const CancellationToken later;
  later.setDeadline(CancellationToken::Clock::now() + std::chrono::hours(1), "never in this test");
  EXPECT_FALSE(later.cancelled());
}

TEST(Cancellation, AChildStopsWithItsParentAndNotTheOtherWayRound) {
  const CancellationToken parent;
  const CancellationToken child = CancellationToken::childOf(parent);
  const CancellationToken other_child = CancellationToken::childOf(parent);
  other_child.cancel("only this call");
  EXPECT_FALSE(parent.cancelled());
  EXPECT_FALSE(child.cancelled());
  parent.cancel("the server is shutting down");
  EXPECT_TRUE(child.cancelled());
  EXPECT_THROW(child.throwIfCancelled("x"), CancelledError);
}

TEST(Cancellation, ScopesNestAndRestoreThePreviousToken) {
  const CancellationToken outer, inner;
  {
    const CancellationScope a(&outer);
    {
      const CancellationScope b(&inner);
      EXPECT_EQ(currentCancellation(), &inner);
    }
    EXPECT_EQ(currentCancellation(), &outer);
  }
  EXPECT_EQ(currentCancellation(), nullptr);
}

TEST(Cancellation, TheTimeDomainForcedResponseStopsAtTheCheckThatSeesTheCancel) {
  const AdhesionLimitCase c = adhesionLimitCase();
  ForcedResponseOptions o;
  o.transient_s = 4.0;
  o.record_s = 400.0;  // 1.6e6 steps: minutes of checks if the loop ran to its end
  constexpr int kStopAtCheck = 3;
  const CountingProbe probe{.stop_at = kStopAtCheck};
  const CancellationToken t;
  t.setProbe(probe, "stopped by the test");
  const CancellationScope scope(&t);
  EXPECT_THROW(forcedResponse(c.model, c.regime, c.loads, o), CancelledError);
  // One check per kCancellationStride steps: stopped at the third, 2048 steps in.
  EXPECT_EQ(probe.calls->load(), kStopAtCheck);
}

TEST(Cancellation, DormandPrinceStopsAtTheCheckThatSeesTheCancel) {
  using State = Eigen::Vector2d;
  const auto oscillator = [](double, const State& y) { return State(y[1], -y[0]); };
  AdaptiveOptions o;
  o.max_step_s = 1e-3;  // 1e6 s of oscillation: 1e9 steps if it ran to its end
  constexpr int kStopAtCheck = 2;
  const CountingProbe probe{.stop_at = kStopAtCheck};
  const CancellationToken t;
  t.setProbe(probe, "stopped by the test");
  const CancellationScope scope(&t);
  long accepted = 0;
  EXPECT_THROW(dormandPrince45(oscillator, 0.0, State(1.0, 0.0), 1e6, o,
                               [&](double, const State&, const State&, double, const State&, const State&) { ++accepted; }),
               CancelledError);
  EXPECT_EQ(probe.calls->load(), kStopAtCheck);
  EXPECT_LE(accepted, kCancellationStride);  // the first check is at step 0, the second at the stride
}

}  // namespace
}  // namespace wheelset
