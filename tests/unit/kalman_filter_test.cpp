// control::KalmanFilter (issue 13): the discretisation against closed forms, the steady state against the
// discrete Riccati equation solved by hand, and the estimate's error against its own covariance.
#include "control/kalman_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dive::control {
namespace {

TEST(KalmanFilter, DoubleIntegratorDiscretisesToTheClosedForm) {
  // x = (position, velocity), u = acceleration, white acceleration noise of density s.
  using Kf = KalmanFilter<2, 1, 1>;
  const double dt = 0.02, s = 3.0;
  Kf::Model m;
  m.a << 0, 1, 0, 0;
  m.b << 0, 1;
  m.c << 1, 0;
  m.process_noise_density << 0, 0, 0, s;
  m.measurement_noise << 1.0;
  Kf kf(m);
  kf.reset(Kf::State::Zero(), Kf::StateMatrix::Identity());
  kf.predict(Kf::Input(2.0), dt);
  // Ad = [[1, dt], [0, 1]], Bd = [dt^2 / 2, dt], Qd = s [[dt^3 / 3, dt^2 / 2], [dt^2 / 2, dt]].
  EXPECT_NEAR(kf.discrete_a()(0, 1), dt, 1e-15);
  EXPECT_NEAR(kf.state()(0), 2.0 * dt * dt / 2, 1e-15);
  EXPECT_NEAR(kf.state()(1), 2.0 * dt, 1e-15);
  EXPECT_NEAR(kf.discrete_process_noise()(0, 0), s * dt * dt * dt / 3, 1e-15);
  EXPECT_NEAR(kf.discrete_process_noise()(0, 1), s * dt * dt / 2, 1e-14);
  EXPECT_NEAR(kf.discrete_process_noise()(1, 1), s * dt, 1e-13);
}

TEST(KalmanFilter, RandomWalkReachesTheRiccatiSteadyState) {
  // x_{k+1} = x_k + w (var q), y = x + v (var r): the prior variance solves P^2 - q P - q r = 0.
  using Kf = KalmanFilter<1, 1, 1>;
  const double q = 0.04, r = 0.25, dt = 1.0;
  Kf::Model m;
  m.a << 0;
  m.b << 0;
  m.c << 1;
  m.process_noise_density << q / dt;
  m.measurement_noise << r;
  Kf kf(m);
  kf.reset(Kf::State::Zero(), Kf::StateMatrix::Constant(10.0));
  for (int k = 0; k < 200; ++k) kf.update(Kf::Measurement(0.0), Kf::Input(0.0), dt);
  const double prior = (q + std::sqrt(q * q + 4 * q * r)) / 2, posterior = prior * r / (prior + r);
  EXPECT_NEAR(kf.covariance()(0, 0), posterior, 1e-12);
}

TEST(KalmanFilter, ErrorMatchesItsCovarianceAndBeatsTheRawMeasurement) {
  // A vehicle's depth as a double integrator driven by white acceleration; depth measured with 5 cm
  // noise (config/profiles/sensor-noise.yaml's size). Over 20 000 samples the filter's depth error
  // variance is its own posterior variance (within sampling error) and well below the sensor's.
  using Kf = KalmanFilter<2, 1, 1>;
  const double dt = 0.02, s = 1e-4, sigma = 0.05;
  Kf::Model m;
  m.a << 0, 1, 0, 0;
  m.b << 0, 1;
  m.c << 1, 0;
  m.process_noise_density << 0, 0, 0, s;
  m.measurement_noise << sigma * sigma;
  Kf kf(m);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> unit;
  Eigen::Vector2d truth(20.0, 0.1);
  kf.reset(Kf::State(20.0, 0.0), (Eigen::Vector2d(1.0, 1.0)).asDiagonal());
  const int warm_up = 2000, n = 20000;
  double sum_sq_filter = 0.0, sum_sq_raw = 0.0, sum_sq_rate = 0.0;
  for (int k = 0; k < warm_up + n; ++k) {
    const double accel = unit(rng) * std::sqrt(s / dt);  // white noise of density s, held over dt
    truth(0) += truth(1) * dt + 0.5 * accel * dt * dt;
    truth(1) += accel * dt;
    const double y = truth(0) + sigma * unit(rng);
    kf.update(Kf::Measurement(y), Kf::Input(0.0), dt);
    if (k < warm_up) continue;
    sum_sq_filter += std::pow(kf.state()(0) - truth(0), 2);
    sum_sq_raw += std::pow(y - truth(0), 2);
    sum_sq_rate += std::pow(kf.state()(1) - truth(1), 2);
  }
  const double var_filter = sum_sq_filter / n, var_raw = sum_sq_raw / n;
  EXPECT_NEAR(var_filter / kf.covariance()(0, 0), 1.0, 0.15);
  EXPECT_NEAR(sum_sq_rate / n / kf.covariance()(1, 1), 1.0, 0.15);  // the rate, never measured
  EXPECT_LT(var_filter, 0.2 * var_raw);
}

TEST(KalmanFilter, ANonPositiveDtOnlyCorrects) {
  using Kf = KalmanFilter<1, 1, 1>;
  Kf::Model m;
  m.a << 1.0;  // would grow the state if it were predicted
  m.b << 1.0;
  m.c << 1.0;
  m.process_noise_density << 1.0;
  m.measurement_noise << 1.0;
  Kf kf(m);
  kf.reset(Kf::State(0.0), Kf::StateMatrix::Constant(1.0));
  kf.update(Kf::Measurement(2.0), Kf::Input(5.0), 0.0);
  EXPECT_DOUBLE_EQ(kf.state()(0), 1.0);  // gain 1 / (1 + 1): halfway to the measurement, no input
  EXPECT_DOUBLE_EQ(kf.covariance()(0, 0), 0.5);
}

}  // namespace
}  // namespace dive::control
