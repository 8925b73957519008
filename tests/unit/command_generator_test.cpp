#include <gtest/gtest.h>

#include <cmath>

#include "control/command_generator.hpp"

using dive::control::CommandGenerator;
using dive::control::CommandGeneratorParams;

// With zeta = 1 and omega1 = omega2 = w the generator is w^4/(s + w)^4, whose step response is
// h* (1 - e^{-wt} (1 + wt + (wt)^2/2 + (wt)^3/6)).
static double analytic_step(double target, double w, double t) {
  const double x = w * t;
  return target * (1.0 - std::exp(-x) * (1.0 + x + x * x / 2.0 + x * x * x / 6.0));
}

TEST(CommandGenerator, MatchesAnalyticStepResponse) {
  const double w = 0.1, target = 30.0, dt = 0.01;
  CommandGenerator gen(CommandGeneratorParams{w, 1.0, w, 1.0});
  double t = 0.0;
  for (double check : {5.0, 20.0, 40.0, 80.0, 150.0}) {
    while (t < check - 1e-9) {
      gen.step(target, dt);
      t += dt;
    }
    EXPECT_NEAR(gen.reference(), analytic_step(target, w, t), 1e-6) << "t=" << t;
  }
}

TEST(CommandGenerator, StartsAtRestAndHasUnitDcGain) {
  CommandGenerator gen(CommandGeneratorParams{});
  EXPECT_DOUBLE_EQ(gen.reference(), 0.0);
  for (int k = 0; k < 60000; ++k) gen.step(12.0, 0.01);  // 600 s
  EXPECT_NEAR(gen.reference(), 12.0, 1e-6);
  EXPECT_NEAR(gen.reference_rate(), 0.0, 1e-6);
}

TEST(CommandGenerator, ResetStartsBumplesslyFromCurrentDepth) {
  CommandGenerator gen(CommandGeneratorParams{});
  gen.reset(25.0);
  gen.step(25.0, 0.1);
  EXPECT_NEAR(gen.reference(), 25.0, 1e-12);
}

TEST(CommandGenerator, RejectsNonPositiveParameters) {
  EXPECT_FALSE((CommandGeneratorParams{0.0, 1.0, 0.1, 1.0}.validate().empty()));
  EXPECT_FALSE((CommandGeneratorParams{0.1, -1.0, 0.1, 1.0}.validate().empty()));
  EXPECT_TRUE(CommandGeneratorParams{}.validate().empty());
}
