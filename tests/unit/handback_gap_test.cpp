// supervision::HandbackGap and read_status: what the DDS lane and the batch watchdog share.
#include <gtest/gtest.h>

#include "supervision/autopilot_report.hpp"

namespace sv = dive::supervision;

TEST(HandbackGap, PairsTheLawsAnswerWithThePlanesOfTheSameStep) {
  sv::HandbackGap gap;
  gap.applied(10, {0.10, -0.20});
  gap.applied(11, {0.30, -0.20});
  gap.law(10, {0.12, -0.25});  // answers state 10: |0.12 - 0.10| = 0.02, |-0.25 + 0.20| = 0.05
  EXPECT_DOUBLE_EQ(gap.gap_rad(), 0.05);
}

TEST(HandbackGap, TheNewestPairWinsAndTheLastOneStandsWithoutANewPair) {
  sv::HandbackGap gap;
  for (std::uint64_t s = 0; s < 5; ++s) gap.applied(s, {0.0, 0.0});
  gap.law(2, {0.4, 0.0});
  gap.law(3, {0.1, 0.0});
  EXPECT_DOUBLE_EQ(gap.gap_rad(), 0.1);  // step 3 is newer than step 2
  gap.law(7, {0.9, 0.0});                // no planes of step 7 yet: not paired
  EXPECT_DOUBLE_EQ(gap.gap_rad(), 0.1);
  gap.applied(7, {0.5, 0.0});
  EXPECT_DOUBLE_EQ(gap.gap_rad(), 0.4);
}

TEST(HandbackGap, AStepThatWrappedTheRingIsNotPairedWithAnOlderOne) {
  sv::HandbackGap gap;
  gap.applied(1, {0.0, 0.0});
  gap.law(65, {0.3, 0.0});  // same slot as step 1 in a 64-entry ring, different step
  EXPECT_DOUBLE_EQ(gap.gap_rad(), 0.0);
}

TEST(ReadStatus, SaturationCountsOnlyWhileTheLawDrives) {
  sv::AutopilotReport r;
  r.healthy = false;
  r.prediction_error_norm = 1.5;
  r.at_projection_bound = 0b101;
  r.bow_saturated = r.stern_saturated = true;
  r.in_control = false;
  sv::SupervisorInputs in;
  sv::read_status(in, r);
  EXPECT_FALSE(in.autopilot_finite);
  EXPECT_DOUBLE_EQ(in.prediction_error_norm, 1.5);
  EXPECT_EQ(in.at_projection_bound, 0b101u);
  EXPECT_FALSE(in.bow_saturated);
  EXPECT_FALSE(in.stern_saturated);
  r.in_control = true;
  sv::read_status(in, r);
  EXPECT_TRUE(in.bow_saturated);
  EXPECT_TRUE(in.stern_saturated);
}
