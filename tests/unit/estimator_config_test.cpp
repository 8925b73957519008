// autopilot.yaml `estimator:` (issue 13): SI in the file, the estimator's ft and rad out; bad values name
// the file and key; the retired measurement_filter section names its successor. And the shipped
// sensor-noise profile flown in-process with its own estimator and law settings (the soak's batch twin).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "model/units.hpp"
#include "noisy_flight.hpp"

using dive::config::ConfigError;
using dive::config::load_sim_config;
using dive::control::EstimatorKind;

namespace {
std::string dir_with_autopilot(const std::string& name, const std::string& autopilot) {
  const auto dir = std::filesystem::temp_directory_path() / ("dive_estimator_config_test_" + name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "autopilot.yaml") << autopilot;
  return dir.string();
}

std::string error_of(const std::string& name, const std::string& autopilot) {
  try {
    load_sim_config(dir_with_autopilot(name, autopilot));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EstimatorConfig, ShippedDefaultIsNone) {
  EXPECT_EQ(load_sim_config(DIVE_CONFIG_DIR).estimator.kind, EstimatorKind::None);
}

TEST(EstimatorConfig, KalmanKeysAreSiConvertedToTheEstimatorsUnits) {
  const auto cfg = load_sim_config(dir_with_autopilot("si", R"(estimator:
  kind: kalman
  kalman:
    heave_accel_density_m2ps3: 0.09290304
    pitch_accel_density_rad2ps3: 2.0e-8
    sensor: {depth_noise_std_m: 0.3048, pitch_noise_std_deg: 45, heave_noise_std_mps: 0.6096, pitch_rate_noise_std_degps: 90}
)"));
  const auto& k = cfg.estimator.kalman;
  EXPECT_EQ(cfg.estimator.kind, EstimatorKind::Kalman);
  EXPECT_NEAR(k.heave_accel_density, 1.0, 1e-12);  // 0.3048^2 m^2/s^3 is 1 ft^2/s^3
  EXPECT_DOUBLE_EQ(k.pitch_accel_density, 2.0e-8);
  EXPECT_NEAR(k.depth_noise_std_ft, 1.0, 1e-12);
  EXPECT_NEAR(k.pitch_noise_std_rad, M_PI / 4, 1e-12);
  EXPECT_NEAR(k.heave_noise_std_ftps, 2.0, 1e-12);
  EXPECT_NEAR(k.pitch_rate_noise_std_radps, M_PI / 2, 1e-12);
}

TEST(EstimatorConfig, UnknownKindNamesTheKeyAndTheKinds) {
  const auto msg = error_of("kind", "estimator: {kind: ekf}\n");
  EXPECT_NE(msg.find("autopilot.yaml: estimator.kind"), std::string::npos) << msg;
  EXPECT_NE(msg.find("none, low_pass, kalman"), std::string::npos) << msg;
}

TEST(EstimatorConfig, ZeroSensorSigmaIsRefusedWithItsKey) {
  const auto msg = error_of("sigma", "estimator: {kind: kalman, kalman: {sensor: {depth_noise_std_m: 0}}}\n");
  EXPECT_NE(msg.find("autopilot.yaml: estimator.kalman.sensor.depth_noise_std_m"), std::string::npos) << msg;
}

TEST(EstimatorConfig, NegativeDensityIsRefusedWithItsKey) {
  const auto msg = error_of("density", "estimator: {kind: kalman, kalman: {pitch_accel_density_rad2ps3: -1}}\n");
  EXPECT_NE(msg.find("estimator.kalman.pitch_accel_density_rad2ps3"), std::string::npos) << msg;
}

TEST(EstimatorConfig, LowPassWithNothingToFilterIsRefused) {
  const auto msg = error_of("lowpass0", "estimator: {kind: low_pass}\n");
  EXPECT_NE(msg.find("autopilot.yaml: estimator.low_pass"), std::string::npos) << msg;
  EXPECT_TRUE(error_of("lowpass", "estimator: {kind: low_pass, low_pass: {depth_tau_s: 4}}\n").empty());
}

TEST(EstimatorConfig, RetiredMeasurementFilterNamesItsSuccessor) {
  const auto msg = error_of("retired", "measurement_filter: {depth_tau_s: 4.0}\n");
  EXPECT_NE(msg.find("autopilot.yaml: measurement_filter: this key was removed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("kind: low_pass"), std::string::npos) << msg;
}

TEST(EstimatorConfig, TypoInKalmanIsRefused) {
  const auto msg = error_of("typo", "estimator: {kind: kalman, kalman: {heave_accel_density: 1}}\n");
  EXPECT_NE(msg.find("estimator.kalman.heave_accel_density"), std::string::npos) << msg;
}

namespace {
// The shipped config with the sensor-noise profile's `config: autopilot.yaml:` overrides read over it, as
// tools/dive-soak merges them (each reader only sets the keys present).
dive::sim::SimConfig sensor_noise_profile_config() {
  auto cfg = load_sim_config(DIVE_CONFIG_DIR);
  const std::string file = std::string(DIVE_PROFILE_DIR) + "/sensor-noise.yaml";
  const YAML::Node overrides = YAML::LoadFile(file)["config"]["autopilot.yaml"];
  dive::config::ParamReader root(overrides, file, "config.autopilot.yaml");
  dive::config::read_autopilot(root.child("autopilot"), cfg.autopilot, cfg.scenario.uncertainty_au);
  dive::config::read_estimator(root.child("estimator"), cfg.estimator);
  root.reject_unknown();
  return cfg;
}
}  // namespace

// The profile's own thresholds (pass: max_settled_error_m 0.35, max_pitch_deg 2.0), on the measured depth
// as dive-soak judges it, over one 600 s period (the dive and the return) without a watchdog: the law
// behind the profile's Kalman estimator flies it on its own. And the stern, which the pitch noise drove
// behind the old low-pass (its 4 / 0.5 / 4 / 0.5 s time constants and the same kf), works less than half
// as hard: the estimator, not only a slower law, is what calms it. (The bow answers the sea's heave, which
// the filter passes on as it must since its process noise is that sea: about as hard as behind the
// low-pass; docs/soak.md.)
TEST(SensorNoiseProfile, KalmanEstimatorFliesItInsideItsThresholds) {
  auto cfg = sensor_noise_profile_config();
  ASSERT_EQ(cfg.estimator.kind, EstimatorKind::Kalman);
  EXPECT_NEAR(cfg.estimator.kalman.depth_noise_std_ft, dive::model::ft_from_m(0.05), 1e-12);  // the profile's sensor
  const auto kalman = dive::test::fly_sensor_noise_profile(cfg);
  EXPECT_GT(kalman.dropped, 0);
  EXPECT_LT(kalman.settled_error_m, 0.35);
  EXPECT_LT(kalman.max_pitch_deg, 2.0);

  auto low_pass_cfg = cfg;
  low_pass_cfg.estimator.kind = EstimatorKind::LowPass;
  low_pass_cfg.estimator.low_pass = {4.0, 0.5, 4.0, 0.5};
  const auto low_pass = dive::test::fly_sensor_noise_profile(low_pass_cfg);
  EXPECT_LT(kalman.stern_rate_rms_degps, 0.5 * low_pass.stern_rate_rms_degps);
}

// The profile's process noise is its sea: plant.yaml's disturbance force Zd and moment Md are white noise
// through 1/(s + a) with a stationary std of force_std_per_scale (moment_std_per_scale) at scale 1, so
// their spectral density below the pole is 2 std^2 / a; the nominal model turns a unit Zd (Md) into
// heave and pitch accelerations (its inverse mass matrix), so the white accelerations the filter assumes
// have densities sum over {Zd, Md} of 2 std^2 / a * (d accel / d input)^2. The profile types the result
// to three digits.
TEST(SensorNoiseProfile, ProcessNoiseIsTheProfilesSea) {
  const auto cfg = sensor_noise_profile_config();
  const std::string profile = std::string(DIVE_PROFILE_DIR) + "/sensor-noise.yaml";
  const double scale = YAML::LoadFile(profile)["disturbance"]["scale"].as<double>();
  const dive::model::DivePlaneModel nominal(cfg.plant);
  const dive::model::PlantState rest{};
  const auto still = nominal.derivative(rest, {}, {});
  const auto per_force = nominal.derivative(rest, {}, {1.0, 0.0});
  const auto per_moment = nominal.derivative(rest, {}, {0.0, 1.0});
  const double a = cfg.disturbance.filter_pole_radps;
  const double force_density = 2.0 * std::pow(scale * cfg.disturbance.force_std_per_scale, 2) / a;
  const double moment_density = 2.0 * std::pow(scale * cfg.disturbance.moment_std_per_scale, 2) / a;
  const double heave = force_density * std::pow(per_force.heave_accel - still.heave_accel, 2) +
                       moment_density * std::pow(per_moment.heave_accel - still.heave_accel, 2);
  const double pitch = force_density * std::pow(per_force.pitch_accel - still.pitch_accel, 2) +
                       moment_density * std::pow(per_moment.pitch_accel - still.pitch_accel, 2);
  EXPECT_NEAR(cfg.estimator.kalman.heave_accel_density / heave, 1.0, 5e-3) << heave << " ft^2/s^3";
  EXPECT_NEAR(cfg.estimator.kalman.pitch_accel_density / pitch, 1.0, 5e-3) << pitch << " rad^2/s^3";
}

namespace {
// The largest |x_hat - x| the law reports (what the watchdog's prediction-error detector judges) from
// from_s on, the law flying the profile's sea (its disturbance section) and sensors on its own
// (tests/unit/noisy_flight.hpp's sensors and manoeuvre: 20 m -> 29.144 m, back at 300 s, every 600 s).
double max_prediction_error(const dive::sim::SimConfig& cfg, double duration_s, double from_s) {
  namespace model = dive::model;
  constexpr double kStepS = 0.02, kPeriodS = 600.0;
  const double start_m = 20.0, deep_m = 29.144;
  model::WorldParams wp{cfg.plant, cfg.disturbance, {}, dive::test::sensor_noise_profile_sensors(),
                        model::ft_from_m(start_m)};
  const YAML::Node sea = YAML::LoadFile(std::string(DIVE_PROFILE_DIR) + "/sensor-noise.yaml")["disturbance"];
  wp.disturbance.scale = sea["scale"].as<double>();
  wp.disturbance.seed = sea["seed"].as<std::uint64_t>();
  model::World world(wp);
  dive::control::DepthAutopilot autopilot(dive::sim::depth_autopilot_params(cfg, {}),
                                          dive::sim::design_input_matrix(world.model(), cfg.scenario.uncertainty_au));
  model::PlaneAngles command = world.applied();
  double target_m = -1.0, worst = 0.0;
  for (long k = 0; k < std::lround(duration_s / kStepS); ++k) {
    const double t = static_cast<double>(k) * kStepS;
    const double wanted_m = std::fmod(t, kPeriodS) < kPeriodS / 2 ? deep_m : start_m;
    if (wanted_m != target_m) {
      target_m = wanted_m;
      autopilot.set_target(model::ft_from_m(target_m), model::ft_from_m(0.25));  // services.yaml's rate limit
    }
    if (const auto measured = world.measure()) {
      command = autopilot.update({*measured, t, world.applied()}).command;
      if (t >= from_s) worst = std::max(worst, autopilot.law_status().prediction_error_norm);
    }
    world.step(command, kStepS);
  }
  return worst;
}
}  // namespace

// What failed the first Kalman soak (PREDICTION_ERROR at 1608 s, docs/soak.md): the estimator's depth
// moved faster than its own depth rate said (the gauge pulling a lagging estimate back), which the L1
// adaptation cannot cancel (it acts on accelerations), so the law's predicted depth drifted from it. Over
// the first 1800 s of the profile's sea (the soak tripped at 1608 s), after the watchdog's start-up
// recovery_s, the law's prediction error stays under watchdog.yaml's bound with the profile's process noise,
// and goes above it with the heave density the failed soak flew.
TEST(SensorNoiseProfile, PredictionErrorStaysUnderTheWatchdogsBound) {
  const auto cfg = sensor_noise_profile_config();
  const auto watchdog = dive::config::load_watchdog_config(DIVE_CONFIG_DIR).supervisor;
  EXPECT_LT(max_prediction_error(cfg, 1800.0, watchdog.recovery_s), watchdog.prediction_error_bound);
  // The heave density the failed soak flew (autopilot.yaml's default then), 35x below the sea's: the
  // soak's failure again.
  auto trusting = cfg;
  trusting.estimator.kalman.heave_accel_density = 1e-6;  // ft^2/s^3 (9.290304e-08 m^2/s^3)
  ASSERT_LT(trusting.estimator.kalman.heave_accel_density, 0.1 * cfg.estimator.kalman.heave_accel_density);
  EXPECT_GT(max_prediction_error(trusting, 1800.0, watchdog.recovery_s), watchdog.prediction_error_bound);
}
