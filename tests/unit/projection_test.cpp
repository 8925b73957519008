#include <gtest/gtest.h>

#include "control/projection.hpp"

using dive::control::at_bound;
using dive::control::clamp_to_bounds;
using dive::control::project;
using dive::control::projection_convex;
using dive::control::ProjectionBounds;

TEST(Projection, EqualsFInsideTheInnerSet) {
  const ProjectionBounds b{-20, 20, 1e-4};
  for (double p : {-19.0, -5.0, 0.0, 3.0, 19.0})
    for (double f : {-7.5, 0.0, 2.0}) EXPECT_DOUBLE_EQ(project(p, f, b), f) << "p=" << p << " f=" << f;
}

TEST(Projection, ConvexFunctionIsZeroAtInnerBoundAndOneAtOuterBound) {
  const ProjectionBounds b{1e-4, 20, 1e-4};
  const double inner = b.centre() + b.half_width() / std::sqrt(1.0 + b.epsilon);
  EXPECT_NEAR(projection_convex(inner, b), 0.0, 1e-9);
  EXPECT_NEAR(projection_convex(b.upper, b), 1.0, 1e-9);
  EXPECT_NEAR(projection_convex(b.lower, b), 1.0, 1e-9);
}

TEST(Projection, OutwardUpdateVanishesOnTheBoundInwardPasses) {
  const ProjectionBounds b{-20, 20, 1e-4};
  EXPECT_NEAR(project(20.0, 5.0, b), 0.0, 1e-9);   // pushing out at the bound: stopped
  EXPECT_DOUBLE_EQ(project(20.0, -5.0, b), -5.0);  // pulling in: untouched
  EXPECT_NEAR(project(-20.0, -5.0, b), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(project(-20.0, 5.0, b), 5.0);
}

TEST(Projection, IntegratedEstimateNeverLeavesItsBounds) {
  // A large outward gradient, forward Euler as a discrete law would step, plus the clamp.
  const ProjectionBounds b{1e-4, 20, 1e-4};
  for (double f : {1e3, -1e3, 1e6, -1e6}) {
    double p = 10.0;
    for (int k = 0; k < 10000; ++k) {
      p = clamp_to_bounds(p + 1e-3 * project(p, f, b), b);
      ASSERT_GE(p, b.lower);
      ASSERT_LE(p, b.upper);
    }
    EXPECT_TRUE(at_bound(p, b));
  }
}
