// Gust steps and the sensor channel of soak profiles (common/model/environment.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "model/environment.hpp"

using dive::model::GustSchedule;
using dive::model::GustStep;
using dive::model::PlantState;
using dive::model::SensorChannel;
using dive::model::SensorParams;

TEST(GustSchedule, StepsAddWhileActiveAndVanishAtTheirEnd) {
  const GustSchedule gusts({{10.0, 5.0, 1000.0, -2000.0}, {12.0, 10.0, 500.0, 0.0}});
  EXPECT_EQ(gusts.at(9.999).force_z, 0.0);
  EXPECT_EQ(gusts.at(10.0).force_z, 1000.0);  // start inclusive
  EXPECT_EQ(gusts.at(10.0).moment_m, -2000.0);
  EXPECT_EQ(gusts.at(13.0).force_z, 1500.0);  // overlapping gusts add
  EXPECT_EQ(gusts.at(15.0).force_z, 500.0);   // end exclusive: the first one is gone
  EXPECT_EQ(gusts.at(15.0).moment_m, 0.0);
  EXPECT_EQ(gusts.at(22.0).force_z, 0.0);
}

TEST(SensorChannel, NoNoiseAndNoDropoutIsTheTruth) {
  SensorChannel sensor(SensorParams{});
  const PlantState truth{0.3, 0.01, -0.002, 55.0};
  for (int i = 0; i < 1000; ++i) {
    const auto m = sensor.measure(truth);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->depth_ft, truth.depth_ft);
    EXPECT_EQ(m->pitch_rad, truth.pitch_rad);
  }
}

TEST(SensorChannel, NoiseHasTheRequestedStandardDeviationAndNoBias) {
  SensorParams p;
  p.depth_noise_std_ft = 0.5;
  p.pitch_noise_std_rad = 0.001;
  SensorChannel sensor(p);
  const PlantState truth{0.0, 0.02, 0.0, 100.0};
  constexpr int n = 100000;
  double sum = 0, sum_sq = 0, pitch_sq = 0;
  for (int i = 0; i < n; ++i) {
    const auto m = *sensor.measure(truth);
    sum += m.depth_ft - truth.depth_ft;
    sum_sq += (m.depth_ft - truth.depth_ft) * (m.depth_ft - truth.depth_ft);
    pitch_sq += (m.pitch_rad - truth.pitch_rad) * (m.pitch_rad - truth.pitch_rad);
    EXPECT_EQ(m.heave_ftps, 0.0);  // zero std: that channel stays exact
  }
  // Sample std of n Gaussians is within 1 % of sigma with overwhelming probability (se ~ 0.22 %).
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.5, 0.005);
  EXPECT_NEAR(std::sqrt(pitch_sq / n), 0.001, 1e-5);
  EXPECT_NEAR(sum / n, 0.0, 5 * 0.5 / std::sqrt(n));  // mean within 5 standard errors
}

TEST(SensorChannel, DropoutsHaveTheExpectedRateAndBurstLength) {
  SensorParams p;
  p.dropout_probability = 0.01;
  p.dropout_max_samples = 5;
  SensorChannel sensor(p);
  constexpr int n = 400000;
  int dropped = 0, run = 0, longest = 0, bursts = 0;
  for (int i = 0; i < n; ++i) {
    if (sensor.measure(PlantState{})) {
      run = 0;
    } else {
      ++dropped;
      if (run++ == 0) ++bursts;
      longest = std::max(longest, run);
    }
  }
  // Each delivered sample is followed by a burst with probability p of mean length (1+5)/2 = 3:
  // dropped fraction p*3 / (1 + p*3) = 0.029126.
  EXPECT_NEAR(static_cast<double>(dropped) / n, 0.03 / 1.03, 0.0015);
  EXPECT_NEAR(static_cast<double>(dropped) / bursts, 3.0, 0.1);
  EXPECT_EQ(longest, 5);  // bursts never run into each other
  EXPECT_EQ(sensor.dropped(), static_cast<std::uint64_t>(dropped));
}

TEST(SensorChannel, InvalidParametersAreNamed) {
  SensorParams p;
  p.dropout_probability = 1.0;
  EXPECT_NE(p.validate().find("dropout_probability"), std::string::npos);
  p = {};
  p.depth_noise_std_ft = -1.0;
  EXPECT_FALSE(p.validate().empty());
  p = {};
  p.dropout_max_samples = 0;
  EXPECT_NE(p.validate().find("dropout_max_samples"), std::string::npos);
}
