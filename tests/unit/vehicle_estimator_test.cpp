// control::VehicleEstimator (issue 13): the Kalman filter on the nominal model, flown against the nonlinear
// plant (model::World) with the sensor-noise profile's sensors (config/profiles/sensor-noise.yaml).
#include "control/vehicle_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "model/units.hpp"
#include "model/world.hpp"

namespace dive::control {
namespace {

constexpr double kFtPerM = 1.0 / 0.3048;

model::SensorParams profile_sensors() {  // config/profiles/sensor-noise.yaml, no dropouts
  model::SensorParams s;
  s.depth_noise_std_ft = 0.05 * kFtPerM;
  s.pitch_noise_std_rad = 0.05 * model::kRadPerDeg;
  s.heave_noise_std_ftps = 0.01 * kFtPerM;
  s.pitch_rate_noise_std_radps = 0.02 * model::kRadPerDeg;
  s.seed = 32;
  return s;
}

VehicleEstimatorParams estimator_for(const model::SensorParams& s) {
  VehicleEstimatorParams p;
  p.depth_noise_std_ft = s.depth_noise_std_ft;
  p.pitch_noise_std_rad = s.pitch_noise_std_rad;
  p.heave_noise_std_ftps = s.heave_noise_std_ftps;
  p.pitch_rate_noise_std_radps = s.pitch_rate_noise_std_radps;
  p.heave_accel_density = 1e-4;  // the nominal model's residual: nonlinear terms at a few degrees
  p.pitch_accel_density = 1e-8;
  return p;
}

struct Errors {
  double depth_rms_ft = 0.0, pitch_rms_rad = 0.0, raw_depth_rms_ft = 0.0, raw_pitch_rms_rad = 0.0;
};

// The vehicle under fixed planes (a gentle dive) in calm water for 120 s at 50 Hz; errors after 20 s.
Errors fly(const model::PlaneAngles& planes) {
  model::WorldParams wp;
  wp.sensor = profile_sensors();
  wp.initial_depth_ft = 20.0 * kFtPerM;
  model::World world(wp);
  VehicleEstimator estimator(world.model(), wp.plant.speed_ftps, estimator_for(wp.sensor));
  const double dt = 0.02;
  Errors e;
  int n = 0;
  for (int k = 0; k < 6000; ++k) {
    const auto measured = world.measure();
    const auto estimate = estimator.update(*measured, world.applied(), dt);
    if (k >= 1000) {
      const auto& truth = world.state();
      e.depth_rms_ft += std::pow(estimate.depth_ft - truth.depth_ft, 2);
      e.pitch_rms_rad += std::pow(estimate.pitch_rad - truth.pitch_rad, 2);
      e.raw_depth_rms_ft += std::pow(measured->depth_ft - truth.depth_ft, 2);
      e.raw_pitch_rms_rad += std::pow(measured->pitch_rad - truth.pitch_rad, 2);
      ++n;
    }
    world.step(planes, dt);
  }
  for (double* v : {&e.depth_rms_ft, &e.pitch_rms_rad, &e.raw_depth_rms_ft, &e.raw_pitch_rms_rad}) *v = std::sqrt(*v / n);
  return e;
}

TEST(VehicleEstimator, CutsTheSensorNoiseOnTheNonlinearPlant) {
  // 2 deg of bow, -1 deg of stern: the vehicle pitches and changes depth at a steady rate.
  const auto e = fly({2.0 * model::kRadPerDeg, -1.0 * model::kRadPerDeg});
  EXPECT_NEAR(e.raw_depth_rms_ft, 0.05 * kFtPerM, 0.01);  // the sensor is what the profile says
  EXPECT_LT(e.depth_rms_ft, 0.5 * e.raw_depth_rms_ft) << e.depth_rms_ft;
  EXPECT_LT(e.pitch_rms_rad, 0.5 * e.raw_pitch_rms_rad) << e.pitch_rms_rad;
}

TEST(VehicleEstimator, RefusesAPerfectSensor) {
  VehicleEstimatorParams p = estimator_for(profile_sensors());
  EXPECT_TRUE(p.validate().empty());
  p.depth_noise_std_ft = 0.0;
  EXPECT_FALSE(p.validate().empty());
  p = estimator_for(profile_sensors());
  p.heave_accel_density = -1.0;
  EXPECT_FALSE(p.validate().empty());
}

}  // namespace
}  // namespace dive::control
