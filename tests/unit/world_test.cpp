// World: plant, actuator, sea, gusts and sensor as one steppable object (dive-plant and dive-sim).
#include <gtest/gtest.h>

#include <cmath>

#include "model/units.hpp"
#include "model/world.hpp"

using dive::model::Disturbance;
using dive::model::DivePlaneModel;
using dive::model::kRadPerDeg;
using dive::model::PlaneAngles;
using dive::model::PlantState;
using dive::model::World;
using dive::model::WorldParams;

namespace {
constexpr double kStepS = 0.02;
}

// At rest with level planes and a calm sea nothing moves (the paper's equilibrium).
TEST(World, AllZeroCase) {
  World w(WorldParams{});
  for (int k = 0; k < 1000; ++k) w.step({}, kStepS);
  EXPECT_EQ(w.state().depth_ft, 0.0);
  EXPECT_EQ(w.state().pitch_rad, 0.0);
  EXPECT_EQ(w.steps(), 1000u);
  EXPECT_DOUBLE_EQ(w.time_s(), 1000 * kStepS);
}

TEST(World, StartsAtTheInitialDepth) {
  WorldParams p;
  p.initial_depth_ft = 100.0;
  World w(p);
  EXPECT_EQ(w.state().depth_ft, 100.0);
  ASSERT_TRUE(w.measure());
  EXPECT_EQ(w.measure()->depth_ft, 100.0);  // perfect sensors by default
}

// A step is the model's RK4 step with the planes the actuator applies.
TEST(World, StepIsTheModelsStepWithTheAppliedPlanes) {
  const WorldParams p;
  World w(p);
  const DivePlaneModel model(p.plant);
  const PlaneAngles command{10.0 * kRadPerDeg, -5.0 * kRadPerDeg};
  PlantState expected{};
  for (int k = 0; k < 50; ++k) {
    w.step(command, kStepS);
    expected = model.step_rk4(expected, command, Disturbance{}, kStepS);
  }
  EXPECT_EQ(w.state().depth_ft, expected.depth_ft);
  EXPECT_EQ(w.state().pitch_rad, expected.pitch_rad);
  EXPECT_EQ(w.applied().bow_rad, command.bow_rad);
}

// The planes saturate at plane_limit_deg (30 deg) and move at most plane_rate_limit_degps.
TEST(World, ActuatorSaturatesAndRateLimits) {
  WorldParams p;
  p.plant.plane_rate_limit_degps = 5.0;
  World w(p);
  w.step({60.0 * kRadPerDeg, -60.0 * kRadPerDeg}, 1.0);
  EXPECT_NEAR(w.applied().bow_rad, 5.0 * kRadPerDeg, 1e-15);
  for (int k = 0; k < 10; ++k) w.step({60.0 * kRadPerDeg, -60.0 * kRadPerDeg}, 1.0);
  EXPECT_NEAR(w.applied().bow_rad, 30.0 * kRadPerDeg, 1e-15);
  EXPECT_NEAR(w.applied().stern_rad, -30.0 * kRadPerDeg, 1e-15);
}

// A gust acts from its start (inclusive) for its duration, at the step's start time k * dt.
TEST(World, GustActsOverItsWindow) {
  WorldParams p;
  p.gusts = {{.start_s = 1.0, .duration_s = 1.0, .force_z = 5e4, .moment_m = 0.0}};
  World w(p);
  const DivePlaneModel model(p.plant);
  PlantState expected{};
  for (int k = 0; k < 150; ++k) {
    const double t = k * kStepS;
    const Disturbance d{t >= 1.0 && t < 2.0 ? 5e4 : 0.0, 0.0};
    w.step({}, kStepS);
    expected = model.step_rk4(expected, {}, d, kStepS);
  }
  EXPECT_NE(w.state().heave_ftps, 0.0);
  EXPECT_DOUBLE_EQ(w.state().heave_ftps, expected.heave_ftps);
  EXPECT_DOUBLE_EQ(w.state().depth_ft, expected.depth_ft);
}

// The sensor model drops samples as configured; the truth is unaffected.
TEST(World, SensorDropoutLosesSamplesNotState) {
  WorldParams p;
  p.sensor.dropout_probability = 1.0;  // every delivered sample is followed by a dropout of 1
  p.sensor.dropout_max_samples = 1;
  World w(p);
  int delivered = 0;
  for (int k = 0; k < 10; ++k) delivered += w.measure() ? 1 : 0;
  EXPECT_EQ(delivered, 5);
  EXPECT_EQ(w.sensor_dropped(), 5u);
}
