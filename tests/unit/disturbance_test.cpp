#include <gtest/gtest.h>

#include <cmath>

#include "model/disturbance.hpp"

using namespace dive::model;

TEST(Disturbance, OffWhenScaleIsZero) {
  DisturbanceGenerator gen(DisturbanceParams{});
  for (int k = 0; k < 100; ++k) {
    const auto d = gen.next(0.01);
    EXPECT_EQ(d.force_z, 0.0);
    EXPECT_EQ(d.moment_m, 0.0);
  }
}

TEST(Disturbance, StationaryStdMatchesTheRequestAndScales) {
  for (double scale : {1.0, 5.0}) {
    DisturbanceParams p;
    p.scale = scale;
    p.seed = 7;
    DisturbanceGenerator gen(p);
    double sum2_f = 0, sum2_m = 0;
    const int n = 2'000'000;  // 20000 s at 10 ms: many filter time constants (0.2 s)
    for (int k = 0; k < n; ++k) {
      const auto d = gen.next(0.01);
      sum2_f += d.force_z * d.force_z;
      sum2_m += d.moment_m * d.moment_m;
    }
    EXPECT_NEAR(std::sqrt(sum2_f / n), scale * p.force_std_per_scale, 0.03 * scale * p.force_std_per_scale);
    EXPECT_NEAR(std::sqrt(sum2_m / n), scale * p.moment_std_per_scale, 0.03 * scale * p.moment_std_per_scale);
  }
}

// The sea's strength must not depend on who steps it: the plant steps at 20 ms over a 10 ms hold,
// dive-sim at 1 ms. The stationary std of Zd, Md is the configured one (3000 per 1x) at every step.
class DisturbanceStepSize : public ::testing::TestWithParam<double> {};

TEST_P(DisturbanceStepSize, StationaryStdIsIndependentOfTheStep) {
  const double dt_s = GetParam();
  DisturbanceParams p;
  p.scale = 5.0;
  p.seed = 11;
  DisturbanceGenerator gen(p);
  // 40000 s of sea: the 0.2 s filter time constant gives ~1e5 independent samples, so the estimate
  // of the std is good to well under 1 %.
  const auto n = static_cast<long>(40000.0 / dt_s);
  double sum2_f = 0, sum2_m = 0;
  for (long k = 0; k < n; ++k) {
    const auto d = gen.next(dt_s);
    sum2_f += d.force_z * d.force_z;
    sum2_m += d.moment_m * d.moment_m;
  }
  const double want_f = p.scale * p.force_std_per_scale, want_m = p.scale * p.moment_std_per_scale;
  EXPECT_NEAR(std::sqrt(sum2_f / n), want_f, 0.03 * want_f) << "dt " << dt_s << " s";
  EXPECT_NEAR(std::sqrt(sum2_m / n), want_m, 0.03 * want_m) << "dt " << dt_s << " s";
}

INSTANTIATE_TEST_SUITE_P(PlantAndSimSteps, DisturbanceStepSize, ::testing::Values(0.001, 0.01, 0.02, 0.05));

TEST(Disturbance, AStepAcrossSeveralHoldsEqualsTheSameTimeInHoldSizedSteps) {
  // One 20 ms step over a 10 ms hold integrates exactly what two 10 ms steps do.
  DisturbanceParams p;
  p.scale = 1.0;
  p.seed = 3;
  FilteredNoise coarse(3000.0, p.filter_pole_radps, 0.01, 5), fine(3000.0, p.filter_pole_radps, 0.01, 5);
  for (int k = 0; k < 1000; ++k) {
    const double c = coarse.advance(0.02);
    fine.advance(0.01);
    const double f = fine.advance(0.01);
    ASSERT_NEAR(c, f, 1e-9 * 3000.0) << "step " << k;
  }
}

TEST(Disturbance, SeededAndDistinctChannels) {
  DisturbanceParams p;
  p.scale = 1.0;
  DisturbanceGenerator a(p), b(p);
  p.seed = 2;
  DisturbanceGenerator c(p);
  bool differs_from_other_seed = false, channels_differ = false;
  for (int k = 0; k < 1000; ++k) {
    const auto da = a.next(0.01), db = b.next(0.01), dc = c.next(0.01);
    EXPECT_EQ(da.force_z, db.force_z);
    differs_from_other_seed |= da.force_z != dc.force_z;
    channels_differ |= da.force_z != da.moment_m;
  }
  EXPECT_TRUE(differs_from_other_seed);
  EXPECT_TRUE(channels_differ);
}

TEST(Disturbance, FilterBandwidthIsThePole) {
  // Lag-1 autocorrelation of the filtered output at lag tau approaches e^{-5 tau} for white input.
  DisturbanceParams p;
  p.scale = 1.0;
  p.noise_sample_time_s = 0.001;
  DisturbanceGenerator gen(p);
  const double tau = 0.2;
  const int lag = 200;
  std::vector<double> x(400000);
  for (auto& v : x) v = gen.next(0.001).force_z;
  double num = 0, den = 0;
  for (size_t k = 0; k + lag < x.size(); ++k) num += x[k] * x[k + lag];
  for (double v : x) den += v * v;
  EXPECT_NEAR(num / den, std::exp(-5.0 * tau), 0.05);
}
