#include <gtest/gtest.h>

#include <cmath>

#include "control/awake_clock.hpp"

using dive::control::AwakeClock;

namespace {
constexpr double kMaxStepS = 0.04;  // the watchdog's: two 20 ms wait slices
}

TEST(AwakeClock, FollowsWallTimeWhileTheLoopRunsOnTime) {
  AwakeClock clock(kMaxStepS);
  EXPECT_EQ(clock.advance(100.0), 0.0);  // the first reading is the origin
  for (int k = 1; k <= 50; ++k) clock.advance(100.0 + 0.02 * k);
  EXPECT_NEAR(clock.now_s(), 1.0, 1e-9);
  EXPECT_NEAR(clock.stalled_s(), 0.0, 1e-9);
}

TEST(AwakeClock, AStallCountsAsOneStepSoAPausedWatchdogCannotBlameTheAutopilot) {
  AwakeClock clock(kMaxStepS);
  clock.advance(0.0);
  clock.advance(0.02);
  const double before = clock.now_s();
  clock.advance(1.52);  // SIGSTOP for 1.5 s, as in the failing CI cell
  EXPECT_NEAR(clock.now_s() - before, kMaxStepS, 1e-12);
  EXPECT_NEAR(clock.stalled_s(), 1.5 - kMaxStepS, 1e-9);
  // A status taken just before the stop is 0.04 s old on resume, far inside the 0.25 s deadline.
  EXPECT_LT(clock.now_s() - before, 0.25);
}

TEST(AwakeClock, ARealSilenceStillReachesTheDeadlineOnAStarvedMachine) {
  // Scheduled only every 0.1 s (2.5x the clip): a 0.25 s deadline is reached, 2.5x later in wall time.
  AwakeClock clock(kMaxStepS);
  clock.advance(0.0);
  double wall = 0.0;
  while (clock.now_s() < 0.25) clock.advance(wall += 0.1);
  EXPECT_NEAR(wall, 0.7, 1e-9);  // ceil(0.25 / 0.04) = 7 readings
}

TEST(AwakeClock, IgnoresReadingsThatGoBackOrAreNotFinite) {
  AwakeClock clock(kMaxStepS);
  clock.advance(5.0);
  clock.advance(5.02);
  clock.advance(4.0);
  clock.advance(std::nan(""));
  EXPECT_NEAR(clock.now_s(), 0.02, 1e-12);
  clock.advance(5.04);  // measured from the latest reading, not from the one that went back
  EXPECT_NEAR(clock.now_s(), 0.04, 1e-12);
}

TEST(AwakeClock, TellsHowLongAgoTheLastStallEnded) {
  AwakeClock clock(kMaxStepS);
  clock.advance(0.0);
  clock.advance(0.02);
  EXPECT_TRUE(std::isinf(clock.since_last_stall_s()));
  clock.advance(1.52);
  EXPECT_NEAR(clock.since_last_stall_s(), 0.0, 1e-12);
  for (int k = 1; k <= 10; ++k) clock.advance(1.52 + 0.02 * k);
  EXPECT_NEAR(clock.since_last_stall_s(), 0.2, 1e-9);
}
