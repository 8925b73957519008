// Transport delays of the plant (issue 13): the delay line, the World's actuator and sensor delays,
// and their config keys. A delay of N steps must shift the applied planes / the measured state by
// exactly N steps; 0 must be bit-identical to the World without delays.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "config/config_loader.hpp"
#include "model/disturbance.hpp"
#include "model/environment.hpp"
#include "model/transport_delay.hpp"
#include "model/units.hpp"
#include "model/world.hpp"

using dive::model::delay_steps;
using dive::model::kRadPerDeg;
using dive::model::PlaneAngles;
using dive::model::PlantState;
using dive::model::TransportDelay;
using dive::model::World;
using dive::model::WorldParams;

namespace {
constexpr double kStepS = 0.02;  // dive-plant's 50 Hz
constexpr int kSteps = 400;

// A command that changes every step, so a shift by one step is visible.
PlaneAngles command_at(int k) {
  return {20.0 * kRadPerDeg * std::sin(0.05 * k), -10.0 * kRadPerDeg * std::cos(0.031 * k)};
}

struct Trace {
  std::vector<PlaneAngles> applied;  // after step k
  std::vector<PlantState> state;     // after step k
  std::vector<PlantState> measured;  // before step k (what the autopilot would see at sample k)
};

Trace fly(const WorldParams& p) {
  World w(p);
  Trace t;
  for (int k = 0; k < kSteps; ++k) {
    t.measured.push_back(*w.measure());
    w.step(command_at(k), kStepS);
    t.applied.push_back(w.applied());
    t.state.push_back(w.state());
  }
  return t;
}

WorldParams at_depth() {
  WorldParams p;
  p.initial_depth_ft = 100.0;  // at rest: the state before t = 0 is this one
  return p;
}
}  // namespace

TEST(DelaySteps, WholeMultiplesAreExactAndTheRestRoundsUp) {
  EXPECT_EQ(delay_steps(0.0, 0.001), 0u);
  EXPECT_EQ(delay_steps(0.001, 0.001), 1u);
  EXPECT_EQ(delay_steps(0.3, 0.001), 300u);    // 0.3 / 0.001 is not 300 in doubles
  EXPECT_EQ(delay_steps(0.06, 0.02), 3u);
  EXPECT_EQ(delay_steps(0.0015, 0.001), 2u);   // 1.5 steps act as 2
  EXPECT_EQ(delay_steps(0.0001, 0.02), 1u);    // any positive delay is at least one step
  EXPECT_EQ(delay_steps(0.02 * (1.0 + 1e-6), 0.02), 2u);
}

TEST(TransportDelayLine, GivesTheInputOfNStepsAgoAndTheInitialValueBefore) {
  TransportDelay<int> line(3 * kStepS, -1);
  std::vector<int> out;
  for (int k = 0; k < 8; ++k) out.push_back(line.pass(k, kStepS));
  EXPECT_EQ(out, (std::vector<int>{-1, -1, -1, 0, 1, 2, 3, 4}));
}

TEST(TransportDelayLine, ZeroPassesStraightThrough) {
  TransportDelay<int> line(0.0, -1);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(line.pass(k, kStepS), k);
}

// Actuator delay N: the planes (and so the whole motion, the vehicle being at rest before) are the
// undelayed run's, N steps later, bit for bit; during the first N steps the planes stay level.
TEST(WorldDelay, ActuatorDelayShiftsTheAppliedPlanesByExactlyNSteps) {
  for (const int n : {1, 3, 10}) {
    WorldParams p = at_depth();
    const Trace base = fly(p);
    p.plant.actuator_delay_s = n * kStepS;
    const Trace delayed = fly(p);
    for (int k = 0; k < n; ++k) {
      EXPECT_EQ(delayed.applied[k].bow_rad, 0.0);
      EXPECT_EQ(delayed.state[k].depth_ft, 100.0);
    }
    for (int k = n; k < kSteps; ++k) {
      ASSERT_EQ(delayed.applied[k].bow_rad, base.applied[k - n].bow_rad) << "n " << n << " k " << k;
      ASSERT_EQ(delayed.applied[k].stern_rad, base.applied[k - n].stern_rad);
      ASSERT_EQ(delayed.state[k].depth_ft, base.state[k - n].depth_ft);
      ASSERT_EQ(delayed.state[k].pitch_rad, base.state[k - n].pitch_rad);
    }
  }
}

// Sensor delay N: sample k reports the true state of sample k - N (the initial state before);
// the truth itself is not changed by a sensor delay.
TEST(WorldDelay, SensorDelayShiftsTheMeasuredStateByExactlyNSteps) {
  for (const int n : {1, 4, 25}) {
    WorldParams p = at_depth();
    const Trace base = fly(p);
    p.plant.sensor_delay_s = n * kStepS;
    const Trace delayed = fly(p);
    for (int k = 0; k < kSteps; ++k) {
      ASSERT_EQ(delayed.state[k].depth_ft, base.state[k].depth_ft);  // open loop: same truth
      const PlantState& want = k - n >= 0 ? base.measured[k - n] : base.measured[0];
      ASSERT_EQ(delayed.measured[k].depth_ft, want.depth_ft) << "n " << n << " k " << k;
      ASSERT_EQ(delayed.measured[k].pitch_rad, want.pitch_rad);
      ASSERT_EQ(delayed.measured[k].heave_ftps, want.heave_ftps);
      ASSERT_EQ(delayed.measured[k].pitch_rate_radps, want.pitch_rate_radps);
    }
  }
}

// A delay between whole steps acts as the next whole number of steps.
TEST(WorldDelay, FractionalDelaysRoundUpToWholeSteps) {
  WorldParams whole = at_depth(), fractional = at_depth();
  whole.plant.actuator_delay_s = 3 * kStepS;
  whole.plant.sensor_delay_s = 2 * kStepS;
  fractional.plant.actuator_delay_s = 2.5 * kStepS;
  fractional.plant.sensor_delay_s = 1.01 * kStepS;
  const Trace a = fly(whole), b = fly(fractional);
  for (int k = 0; k < kSteps; ++k) {
    ASSERT_EQ(a.applied[k].bow_rad, b.applied[k].bow_rad);
    ASSERT_EQ(a.measured[k].depth_ft, b.measured[k].depth_ft);
  }
}

// Delay 0 (the default) is the World as it was: the model stepped with the actuator's planes under
// the sea, and the sensor channel reading the current state, bit for bit.
TEST(WorldDelay, ZeroDelayIsBitIdenticalToTheUndelayedComposition) {
  WorldParams p = at_depth();
  p.disturbance.scale = 1.0;
  p.sensor.depth_noise_std_ft = 0.2;
  p.sensor.pitch_rate_noise_std_radps = 0.001;
  p.sensor.dropout_probability = 0.05;
  p.sensor.dropout_max_samples = 3;
  p.plant.plane_rate_limit_degps = 4.0;
  World w(p);
  const dive::model::DivePlaneModel model(p.plant);
  dive::model::DisturbanceGenerator sea(p.disturbance);
  dive::model::SensorChannel sensor(p.sensor);
  dive::model::PlaneActuator actuator(p.plant.plane_limit_deg * kRadPerDeg, p.plant.plane_rate_limit_degps * kRadPerDeg);
  PlantState truth{.depth_ft = 100.0};
  for (int k = 0; k < kSteps; ++k) {
    const auto got = w.measure(), want = sensor.measure(truth);
    ASSERT_EQ(got.has_value(), want.has_value());
    if (got) {
      ASSERT_EQ(got->depth_ft, want->depth_ft);
    }
    w.step(command_at(k), kStepS);
    truth = model.step_rk4(truth, actuator.apply(command_at(k), kStepS), sea.next(kStepS), kStepS);
    ASSERT_EQ(w.state().depth_ft, truth.depth_ft);
    ASSERT_EQ(w.state().pitch_rad, truth.pitch_rad);
  }
}

TEST(DelayParams, NegativeOrNonFiniteDelaysAreRefused) {
  for (const double bad : {-0.01, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    dive::model::PlantParams p;
    p.actuator_delay_s = bad;
    EXPECT_NE(p.validate().find("actuator_delay_s"), std::string::npos);
    p = {};
    p.sensor_delay_s = bad;
    EXPECT_NE(p.validate().find("sensor_delay_s"), std::string::npos);
  }
  EXPECT_EQ(dive::model::PlantParams{}.validate(), "");
}

namespace {
std::string config_dir_with_plant(const std::string& name, const std::string& plant_yaml) {
  const auto dir = std::filesystem::temp_directory_path() / ("dive_delay_test_" + name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "plant.yaml") << plant_yaml;
  std::ofstream(dir / "autopilot.yaml") << "";
  return dir.string();
}
}  // namespace

TEST(DelayConfig, ReadsTheDelaysInSecondsFromPlantYaml) {
  const auto cfg = dive::config::load_sim_config(
      config_dir_with_plant("ok", "plant:\n  actuator_delay_s: 0.25\n  sensor_delay_s: 0.1\n"));
  EXPECT_EQ(cfg.plant.actuator_delay_s, 0.25);
  EXPECT_EQ(cfg.plant.sensor_delay_s, 0.1);
}

TEST(DelayConfig, TheShippedPlantHasNoDelays) {
  const auto cfg = dive::config::load_sim_config(DIVE_CONFIG_DIR);
  EXPECT_EQ(cfg.plant.actuator_delay_s, 0.0);
  EXPECT_EQ(cfg.plant.sensor_delay_s, 0.0);
}

TEST(DelayConfig, ABadDelayNamesTheFileAndTheKey) {
  for (const std::string bad : {"-0.5", ".nan", ".inf", "soon"}) {
    const auto dir = config_dir_with_plant("bad", "plant:\n  sensor_delay_s: " + bad + "\n");
    try {
      dive::config::load_sim_config(dir);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const dive::config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("plant.yaml: plant.sensor_delay_s"), std::string::npos) << e.what();
    }
  }
}
