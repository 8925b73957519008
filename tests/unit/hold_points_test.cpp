// dive-plant's hold points (services/dive-plant/hold_points.hpp): simulated times to steps, in order.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "hold_points.hpp"

using dive::plant::HoldPoints;

TEST(HoldPoints, TimesBecomeStepsInOrderAndEachHoldsOnce) {
  HoldPoints h({120.0, 0.0, 100.0, 100.0}, 0.02);  // unordered, one twice: steps 0, 5000, 6000
  ASSERT_EQ(h.steps(), (std::vector<std::uint64_t>{0, 5000, 6000}));
  EXPECT_TRUE(h.holds_at(0));
  EXPECT_FALSE(h.holds_at(5000)) << "only the next hold is due";
  h.release(0);
  EXPECT_FALSE(h.holds_at(0)) << "released: the step is not held again (a republished state)";
  EXPECT_TRUE(h.holds_at(5000));
  EXPECT_EQ(h.remaining(), 2u);
}

TEST(HoldPoints, ATimeBetweenStepsRoundsToTheNearestAndReleasingLaterDropsPassedHolds) {
  HoldPoints h({0.029, 0.051, 1.0}, 0.02);  // 1.45 -> 1, 2.55 -> 3, 50
  ASSERT_EQ(h.steps(), (std::vector<std::uint64_t>{1, 3, 50}));
  h.release(10);  // released at step 10: holds at 1 and 3 are behind the vehicle
  EXPECT_TRUE(h.holds_at(50));
  EXPECT_EQ(h.remaining(), 1u);
}

TEST(HoldPoints, NegativeOrNonFiniteTimesAreRefused) {
  EXPECT_THROW(HoldPoints({-1.0}, 0.02), std::invalid_argument);
  EXPECT_THROW(HoldPoints({std::numeric_limits<double>::quiet_NaN()}, 0.02), std::invalid_argument);
  EXPECT_TRUE(HoldPoints({}, 0.02).empty());
}
