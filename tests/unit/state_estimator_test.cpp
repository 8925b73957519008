// control::StateEstimator (issue 13): what the L1 law sees of the vehicle. kind none is the measurement
// bit for bit; kind kalman on noisy measurements of a nominal-model trajectory (the linear model the
// filter is built from, so the filter's own covariance is the yardstick) beats the raw sensors on
// every channel, across dropouts too.
#include "control/state_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "model/environment.hpp"
#include "model/units.hpp"
#include "noisy_flight.hpp"

namespace dive::control {
namespace {

VehicleEstimatorParams kalman_for(const model::SensorParams& s) {
  VehicleEstimatorParams p;
  p.depth_noise_std_ft = s.depth_noise_std_ft;
  p.pitch_noise_std_rad = s.pitch_noise_std_rad;
  p.heave_noise_std_ftps = s.heave_noise_std_ftps;
  p.pitch_rate_noise_std_radps = s.pitch_rate_noise_std_radps;
  p.heave_accel_density = 1e-6;  // config/autopilot.yaml's, in ft^2/s^3
  p.pitch_accel_density = 1e-12;
  return p;
}

// The truth: the nominal model (no sea, no nonlinear terms) under slowly moving planes, 50 Hz.
struct ChannelErrors {
  Vector4 estimate_sq = Vector4::Zero(), raw_sq = Vector4::Zero();
  int n = 0;
};

ChannelErrors fly(EstimatorKind kind, double dropout_probability) {
  model::PlantParams plant;  // the paper's vehicle, linear terms only
  const model::DivePlaneModel truth_model(plant);
  model::SensorParams sensors = test::sensor_noise_profile_sensors();
  sensors.dropout_probability = dropout_probability;
  model::SensorChannel sensor(sensors);
  StateEstimatorParams p;
  p.kind = kind;
  p.kalman = kalman_for(sensors);
  StateEstimator estimator(p, truth_model, plant.speed_ftps);
  constexpr double kStepS = 0.02;
  model::PlantState truth;
  truth.depth_ft = 60.0;
  ChannelErrors e;
  double last_sample_s = 0.0;
  bool started = false;
  for (int k = 0; k < 15000; ++k) {  // 300 s
    const double t = k * kStepS;
    const model::PlaneAngles planes{model::rad_from_deg(3.0 * std::sin(0.05 * t)),
                                    model::rad_from_deg(-2.0 * std::sin(0.03 * t))};
    if (const auto measured = sensor.measure(truth)) {
      const Vector4 x = started ? estimator.step(*measured, planes, t - last_sample_s) : estimator.restart(*measured);
      started = true;
      last_sample_s = t;
      if (t >= 20.0) {  // past the start-up transient
        const Vector4 real = controller_state(truth, plant.speed_ftps);
        e.estimate_sq += (x - real).cwiseAbs2();
        e.raw_sq += (controller_state(*measured, plant.speed_ftps) - real).cwiseAbs2();
        ++e.n;
      }
    }
    truth = truth_model.step_rk4(truth, planes, {}, kStepS);  // the planes are what the filter is told
  }
  return e;
}

TEST(StateEstimator, NoneIsTheMeasurementBitForBit) {
  const model::PlantParams plant;
  StateEstimator none({}, model::DivePlaneModel(plant), plant.speed_ftps);
  const model::PlantState s{0.3, 0.01, -0.002, 42.0};
  EXPECT_EQ(none.restart(s), controller_state(s, plant.speed_ftps));
  EXPECT_EQ(none.step(s, {0.1, -0.1}, 0.02), controller_state(s, plant.speed_ftps));
  EXPECT_EQ(none.kalman(), nullptr);
}

TEST(StateEstimator, KalmanBeatsTheRawSensorsOnEveryChannel) {
  const auto e = fly(EstimatorKind::Kalman, 0.0);
  ASSERT_GT(e.n, 10000);
  const Vector4 estimate_var = e.estimate_sq / e.n, raw_var = e.raw_sq / e.n;
  // The raw depth is the gauge's 0.05 m (to sampling error): the test measures what it says.
  EXPECT_NEAR(std::sqrt(raw_var(0)), model::ft_from_m(0.05), 0.05 * model::ft_from_m(0.05));
  for (int i = 0; i < 4; ++i) EXPECT_LT(estimate_var(i), 0.5 * raw_var(i)) << "channel " << i;
  // Depth and depth rate: the model ties them to the planes, so the filter does far better than 2x.
  EXPECT_LT(estimate_var(0), 0.1 * raw_var(0));
  EXPECT_LT(estimate_var(2), 0.1 * raw_var(2));
}

TEST(StateEstimator, KalmanErrorMatchesItsOwnCovarianceOnItsOwnModel) {
  // On the model it is built from, with no process noise in the truth, the filter's depth error cannot
  // exceed the variance it claims (within sampling error): its covariance is honest, not optimistic.
  const auto e = fly(EstimatorKind::Kalman, 0.0);
  const model::PlantParams plant;
  StateEstimatorParams p;
  p.kind = EstimatorKind::Kalman;
  p.kalman = kalman_for(test::sensor_noise_profile_sensors());
  StateEstimator estimator(p, model::DivePlaneModel(plant), plant.speed_ftps);
  estimator.restart({});
  for (int k = 0; k < 5000; ++k) estimator.step({}, {}, 0.02);  // the covariance converges; the state is irrelevant
  const double claimed_depth_var = estimator.kalman()->filter().covariance()(3, 3);
  EXPECT_LT(e.estimate_sq(0) / e.n, 1.2 * claimed_depth_var);
}

TEST(StateEstimator, DropoutsAreALongerPredictionNotALoss) {
  // 2 % of samples followed by 1-5 lost ones (4x the profile's rate): the model predicts across them.
  const auto with_gaps = fly(EstimatorKind::Kalman, 0.02);
  const auto without = fly(EstimatorKind::Kalman, 0.0);
  const Vector4 gaps_var = with_gaps.estimate_sq / with_gaps.n, raw_var = with_gaps.raw_sq / with_gaps.n;
  for (int i = 0; i < 4; ++i) EXPECT_LT(gaps_var(i), 0.5 * raw_var(i)) << "channel " << i;
  // Fewer corrections cost a little accuracy, not the estimate: within 30 % of the gap-free depth error.
  EXPECT_LT(gaps_var(0), 1.3 * without.estimate_sq(0) / without.n);
}

TEST(StateEstimator, ParamsAreCheckedForTheChosenKindOnly) {
  StateEstimatorParams p;
  EXPECT_TRUE(p.validate().empty());  // none needs nothing
  p.kind = EstimatorKind::Kalman;
  EXPECT_NE(p.validate().find("kalman"), std::string::npos);  // sensor sigmas 0
  p.kalman = kalman_for(test::sensor_noise_profile_sensors());
  EXPECT_TRUE(p.validate().empty());
  p.kind = EstimatorKind::LowPass;
  EXPECT_NE(p.validate().find("low_pass"), std::string::npos);  // every tau 0 filters nothing
  p.low_pass.depth_tau_s = 4.0;
  EXPECT_TRUE(p.validate().empty());
  p.low_pass.pitch_tau_s = -1.0;
  EXPECT_FALSE(p.validate().empty());
}

}  // namespace
}  // namespace dive::control
