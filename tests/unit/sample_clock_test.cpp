#include <gtest/gtest.h>

#include <cmath>

#include "control/sample_clock.hpp"

using dive::control::SampleClock;
using dive::control::SampleClockParams;
using V = SampleClock::Verdict;

namespace {
constexpr double kStepS = 0.02;  // the plant's 50 Hz step
}

TEST(SampleClock, FirstSampleInitialisesWithoutIntegrating) {
  SampleClock clock;
  const auto t = clock.observe(12.34);
  EXPECT_EQ(t.verdict, V::First);
  EXPECT_EQ(t.dt_s, 0.0);
  EXPECT_TRUE(std::isnan(t.previous_time_s));
  EXPECT_EQ(clock.elapsed_s(), 0.0);
  ASSERT_TRUE(clock.last_time_s());
  EXPECT_DOUBLE_EQ(*clock.last_time_s(), 12.34);
}

TEST(SampleClock, RegularStepsIntegrateTheirDtAndAdvanceTheTimeline) {
  SampleClock clock;
  clock.observe(0.0);
  for (int k = 1; k <= 100; ++k) {
    const auto t = clock.observe(k * kStepS);
    ASSERT_EQ(t.verdict, V::Step);
    EXPECT_NEAR(t.dt_s, kStepS, 1e-12);
  }
  EXPECT_NEAR(clock.elapsed_s(), 100 * kStepS, 1e-9);
}

TEST(SampleClock, ZeroOrSlightlyNegativeDtIsARepeatAndChangesNothing) {
  SampleClock clock;
  clock.observe(1.0);
  clock.observe(1.0 + kStepS);
  // Lockstep republishes the unanswered step: the same time again, many times.
  for (int k = 0; k < 200; ++k) EXPECT_EQ(clock.observe(1.0 + kStepS).verdict, V::Repeat);
  // One step out of order (older than the last, within the reset threshold).
  EXPECT_EQ(clock.observe(1.0).verdict, V::Repeat);
  EXPECT_DOUBLE_EQ(*clock.last_time_s(), 1.0 + kStepS);
  EXPECT_NEAR(clock.elapsed_s(), kStepS, 1e-12);
  EXPECT_EQ(clock.resets(), 0u);
  EXPECT_EQ(clock.observe(1.0 + 2 * kStepS).verdict, V::Step);
}

TEST(SampleClock, TooLargeDtIsAGapThatIntegratesNothingButKeepsTime) {
  SampleClockParams p;
  p.max_dt_s = 0.2;
  SampleClock clock(p);
  clock.observe(10.0);
  const auto t = clock.observe(15.0);  // five seconds without a sample
  EXPECT_EQ(t.verdict, V::Gap);
  EXPECT_EQ(t.dt_s, 0.0);
  EXPECT_NEAR(clock.elapsed_s(), 5.0, 1e-12);  // hold timers see the time that passed
  EXPECT_EQ(clock.observe(15.0 + kStepS).verdict, V::Step);
  // Just at the bound is still a step.
  EXPECT_EQ(clock.observe(15.0 + kStepS + 0.2).verdict, V::Step);
}

TEST(SampleClock, TimeGoingBackIsAResetThatKeepsTheTimelineMonotonic) {
  SampleClock clock;
  clock.observe(0.0);
  for (int k = 1; k <= 500; ++k) clock.observe(k * kStepS);  // 10 s of vehicle time
  const double before = clock.elapsed_s();
  const auto t = clock.observe(0.0);  // the plant restarted from 0
  EXPECT_EQ(t.verdict, V::Reset);
  EXPECT_NEAR(t.previous_time_s, 10.0, 1e-9);
  EXPECT_EQ(clock.resets(), 1u);
  EXPECT_EQ(clock.elapsed_s(), before);  // no negative time, no jump
  // The new plant's steps are integrated normally from there.
  const auto next = clock.observe(kStepS);
  EXPECT_EQ(next.verdict, V::Step);
  EXPECT_NEAR(next.dt_s, kStepS, 1e-12);
  EXPECT_NEAR(clock.elapsed_s(), before + kStepS, 1e-9);
}

TEST(SampleClock, ASmallBackwardJumpThatPersistsIsAResetToo) {
  // A plant restarted 0.1 s after its start: the new times are only slightly behind the last.
  SampleClockParams p;
  p.reset_back_s = 0.2;
  p.max_backward_samples = 3;
  SampleClock clock(p);
  for (int k = 0; k <= 5; ++k) clock.observe(k * kStepS);  // last 0.10 s
  EXPECT_EQ(clock.observe(0.0).verdict, V::Repeat);
  EXPECT_EQ(clock.observe(kStepS).verdict, V::Repeat);
  EXPECT_EQ(clock.observe(2 * kStepS).verdict, V::Reset);
  EXPECT_EQ(clock.observe(3 * kStepS).verdict, V::Step);
}

TEST(SampleClock, NonFiniteTimeIsNeverAccepted) {
  SampleClock clock;
  EXPECT_EQ(clock.observe(std::nan("")).verdict, V::Repeat);
  EXPECT_FALSE(clock.last_time_s());
  clock.observe(1.0);
  EXPECT_EQ(clock.observe(INFINITY).verdict, V::Repeat);
  EXPECT_DOUBLE_EQ(*clock.last_time_s(), 1.0);
}

TEST(SampleClock, ForgetMakesTheNextSampleFirst) {
  SampleClock clock;
  clock.observe(3.0);
  clock.forget();
  EXPECT_EQ(clock.observe(1.0).verdict, V::First);
}

TEST(SampleClock, ValidateNamesTheBadParameter) {
  SampleClockParams p;
  EXPECT_EQ(p.validate(), "");
  p.max_dt_s = p.min_dt_s / 2;
  EXPECT_NE(p.validate().find("max_dt_s"), std::string::npos);
}
