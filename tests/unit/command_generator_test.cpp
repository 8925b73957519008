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

namespace {
struct StepRun {
  double max_rate = 0.0, max_overshoot = 0.0, settling_time_s = 0.0;
};
// Runs a step from rest at the DDS control period (20 ms) and records the reference's peak rate,
// its overshoot past the target and the paper's 2 % settling time.
StepRun run_step(double target, double max_rate, double duration_s) {
  CommandGenerator gen(CommandGeneratorParams{});
  gen.set_max_rate(max_rate);
  const double dt = 0.02;
  StepRun r;
  for (double t = dt; t <= duration_s; t += dt) {
    gen.step(target, dt);
    r.max_rate = std::max(r.max_rate, std::abs(gen.reference_rate()));
    r.max_overshoot = std::max(r.max_overshoot, (gen.reference() - target) * (target > 0 ? 1.0 : -1.0));
    if (std::abs(gen.reference() - target) > 0.02 * std::abs(target)) r.settling_time_s = t;
  }
  return r;
}
}  // namespace

TEST(CommandGenerator, RateLimitLeavesSlowStepsUntouched) {
  // A 9.144 m (30 ft) step peaks at 0.224 w h* = 0.205 m/s: a 0.5 m/s limit never engages, so the
  // trajectory is bit-identical to the paper's filter (Table 3 over DDS keeps its figures).
  CommandGenerator limited(CommandGeneratorParams{}), free(CommandGeneratorParams{});
  limited.set_max_rate(0.5);
  for (int k = 0; k < 20000; ++k) EXPECT_EQ(limited.step(9.144, 0.02), free.step(9.144, 0.02));
}

TEST(CommandGenerator, RateLimitBoundsLargeStepsWithoutOvershoot) {
  // 150 m at w = 0.1 asks 3.36 m/s unlimited, beyond the watchdog's 2 m/s operating limit.
  const auto unlimited = run_step(150.0, 0.0, 2000.0);
  EXPECT_NEAR(unlimited.max_rate, 0.224 * 0.1 * 150.0, 0.01);
  const double limit = 0.5;
  const auto r = run_step(150.0, limit, 2000.0);
  EXPECT_LE(r.max_rate, limit + 1e-12);
  EXPECT_LT(r.max_overshoot, 1e-3);  // the deceleration is the filter's free response: no overshoot
  // The cruise covers most of the step at the limit: 150 m / 0.5 m/s = 300 s, plus the filter's own
  // 4/w = 40 s lag; it cannot be faster than the pure cruise time.
  EXPECT_GT(r.settling_time_s, 150.0 / limit);
  EXPECT_LT(r.settling_time_s, 150.0 / limit + 4.0 / 0.1 + 20.0);
}

TEST(CommandGenerator, RateLimitAppliesToAscentsAndAfterReset) {
  CommandGenerator gen(CommandGeneratorParams{});
  gen.set_max_rate(0.25);
  gen.reset(295.0);
  double max_rate = 0.0, min_depth = 1e9;
  for (int k = 0; k < 100000; ++k) {  // 2000 s
    gen.step(0.0, 0.02);
    max_rate = std::max(max_rate, std::abs(gen.reference_rate()));
    min_depth = std::min(min_depth, gen.reference());
  }
  EXPECT_LE(max_rate, 0.25 + 1e-12);
  EXPECT_GT(min_depth, -1e-3);  // a surfacing reference does not overshoot above the surface
  EXPECT_NEAR(gen.reference(), 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(gen.max_rate(), 0.25);
}
