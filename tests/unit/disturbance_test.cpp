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
