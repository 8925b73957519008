#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/config_loader.hpp"
#include "config/environment_config.hpp"
#include "config/watchdog_config.hpp"

using dive::config::ConfigError;
using dive::config::load_sim_config;

namespace {
std::string write_config(const std::string& name, const std::string& plant, const std::string& autopilot) {
  const auto dir = std::filesystem::temp_directory_path() / ("dive_config_test_" + name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "plant.yaml") << plant;
  std::ofstream(dir / "autopilot.yaml") << autopilot;
  return dir.string();
}

std::string error_of(const std::string& dir) {
  try {
    load_sim_config(dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, ShippedFilesLoadWithThePapersValues) {
  const auto cfg = load_sim_config(DIVE_CONFIG_DIR);
  EXPECT_DOUBLE_EQ(cfg.plant.length_ft, 286.0);
  EXPECT_DOUBLE_EQ(cfg.autopilot.gamma, 1000.0);
  EXPECT_DOUBLE_EQ(cfg.scenario.uncertainty_au, 1.6);
  EXPECT_DOUBLE_EQ(cfg.autopilot.mu_bounds.upper, 20.0);
}

TEST(Config, OutOfRangeValueNamesTheKeyAndRange) {
  const auto msg = error_of(write_config("range", "plant:\n  plane_limit_deg: 120\n", ""));
  EXPECT_NE(msg.find("plant.plane_limit_deg"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0.1, 90]"), std::string::npos) << msg;
}

TEST(Config, WrongTypeNamesTheKey) {
  const auto msg = error_of(write_config("type", "", "autopilot:\n  gamma: lots\n"));
  EXPECT_NE(msg.find("autopilot.gamma"), std::string::npos) << msg;
}

TEST(Config, NanIsRejected) {
  const auto msg = error_of(write_config("nan", "", "autopilot:\n  filter_gain_kf: .nan\n"));
  EXPECT_NE(msg.find("autopilot.filter_gain_kf"), std::string::npos) << msg;
}

TEST(Config, UnknownKeyIsRejected) {
  const auto msg = error_of(write_config("unknown", "plant:\n  lenght_ft: 300\n", ""));
  EXPECT_NE(msg.find("plant.lenght_ft"), std::string::npos) << msg;
}

TEST(Config, NestedKeyNamesItsFullPath) {
  const auto msg =
      error_of(write_config("nested", "", "autopilot:\n  projection:\n    mu: {lower: -20, upper: abc}\n"));
  EXPECT_NE(msg.find("autopilot.projection.mu.upper"), std::string::npos) << msg;
}

TEST(Config, CrossFieldValidationRuns) {
  const auto msg = error_of(write_config("cross", "", "autopilot:\n  projection:\n    sigma: {lower: 5, upper: 1}\n"));
  EXPECT_NE(msg.find("sigma"), std::string::npos) << msg;
}

TEST(Config, MissingDirectoryMeansDefaults) {
  const auto cfg = load_sim_config("/nonexistent/dive/config");
  EXPECT_DOUBLE_EQ(cfg.plant.speed_ftps, 8.43);
}

namespace {
std::string environment_error(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("dive_env_test_" + name + ".yaml");
  std::ofstream(path) << text;
  try {
    dive::config::load_environment(path.string());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(EnvironmentConfig, ConvertsUserUnitsToModelUnits) {
  const auto path = std::filesystem::temp_directory_path() / "dive_env_test_ok.yaml";
  std::ofstream(path) << "gusts:\n  - {start_s: 60, duration_s: 30, force_z: 20000, moment_m: -5000}\n"
                         "sensor: {depth_noise_std_m: 0.3048, pitch_noise_std_deg: 45, dropout_probability: 0.01}\n";
  const auto env = dive::config::load_environment(path.string());
  ASSERT_EQ(env.gusts.size(), 1u);
  EXPECT_DOUBLE_EQ(env.gusts[0].start_s, 60.0);
  EXPECT_DOUBLE_EQ(env.gusts[0].moment_m, -5000.0);
  EXPECT_DOUBLE_EQ(env.sensor.depth_noise_std_ft, 1.0);  // 0.3048 m is 1 ft
  EXPECT_NEAR(env.sensor.pitch_noise_std_rad, M_PI / 4, 1e-12);
  EXPECT_DOUBLE_EQ(env.sensor.dropout_probability, 0.01);
}

TEST(EnvironmentConfig, BadEntriesNameTheirKey) {
  EXPECT_NE(environment_error("gustkey", "gusts:\n  - {start_s: 1, duraton_s: 2}\n").find("gusts[0].duraton_s"),
            std::string::npos);
  EXPECT_NE(environment_error("range", "sensor: {dropout_probability: 1.5}\n").find("sensor.dropout_probability"),
            std::string::npos);
  EXPECT_NE(environment_error("list", "gusts: {start_s: 1}\n").find("gusts"), std::string::npos);
  EXPECT_NE(environment_error("top", "wind: 3\n").find("wind"), std::string::npos);
}

// Every file reads through ParamReader, so every bad value reads "<file>: <key>: <why> (allowed: ...)".
TEST(ParamReaderFormat, OutOfRangeNamesFileKeyValueAndAllowedRangeWithTheLine) {
  const auto msg = error_of(write_config("format", "plant:\n  length_ft: 286.0\n  plane_limit_deg: 120\n", ""));
  const auto file = std::filesystem::temp_directory_path() / "dive_config_test_format" / "plant.yaml";
  EXPECT_EQ(msg, file.string() + ": plant.plane_limit_deg: 120 deg is out of range (allowed: [0.1, 90] deg) [line 3]");
}

TEST(ParamReaderFormat, UnknownKeyListsTheKnownOnes) {
  const auto msg = error_of(write_config("unknown_list", "disturbance:\n  scael: 1\n", ""));
  EXPECT_NE(msg.find("disturbance.scael: unknown key (allowed: filter_pole_radps, force_std_per_scale, "
                     "moment_std_per_scale, noise_sample_time_s, scale, seed)"),
            std::string::npos)
      << msg;
}

namespace {
std::string write_watchdog(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("dive_watchdog_test_" + name);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "watchdog.yaml") << text;
  return dir.string();
}

std::string watchdog_error(const std::string& dir) {
  try {
    dive::config::load_watchdog_config(dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// watchdog.yaml is SI: the backup's Bryson weights in m and m/s, converted to the law's ft at load.
TEST(WatchdogConfig, BackupWeightsInSiBecomeTheLawsFeet) {
  const auto wd = dive::config::load_watchdog_config(DIVE_CONFIG_DIR);
  // The shipped 0.1524 m/s and 0.6096 m are 0.5 ft/s and 2 ft (1 ft = 0.3048 m exactly).
  EXPECT_NEAR(wd.backup.max_heave_ftps, 0.5, 1e-12);
  EXPECT_NEAR(wd.backup.max_depth_error_ft, 2.0, 1e-12);
  EXPECT_NEAR(wd.backup.max_pitch_rad, 3.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(wd.supervisor.bumpless_max_step_rad, 2.0 * M_PI / 180.0, 1e-15);
  const auto one_m = dive::config::load_watchdog_config(write_watchdog("si", "backup: {max_depth_error_m: 1.0}\n"));
  EXPECT_NEAR(one_m.backup.max_depth_error_ft, 1.0 / 0.3048, 1e-12);
}

TEST(WatchdogConfig, FeetKeysAreRefusedWithTheirSiName) {
  const auto heave = watchdog_error(write_watchdog("ftps", "backup: {max_heave_ftps: 0.5}\n"));
  EXPECT_NE(heave.find("backup.max_heave_ftps: this key was removed: config files are in SI: use max_heave_mps"),
            std::string::npos)
      << heave;
  const auto depth = watchdog_error(write_watchdog("ft", "backup: {max_depth_error_ft: 2}\n"));
  EXPECT_NE(depth.find("use max_depth_error_m"), std::string::npos) << depth;
  // A typo lists the keys that exist, not the removed ones.
  const auto typo = watchdog_error(write_watchdog("typo", "backup: {max_heave_mpss: 0.1}\n"));
  EXPECT_NE(typo.find("backup.max_heave_mpss: unknown key (allowed: design_dt_s, max_depth_error_m, max_heave_mps, "
                      "max_pitch_deg, max_pitch_rate_degps, max_plane_deg, reference_omega_radps)"),
            std::string::npos)
      << typo;
}

TEST(WatchdogConfig, DefaultsWithoutAFileAreTheSupervisorsDegrees) {
  const auto wd = dive::config::load_watchdog_config("/nonexistent/dive/config");
  EXPECT_NEAR(wd.supervisor.max_pitch_rad, 20.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(wd.backup.plane_limit_rad, 30.0 * M_PI / 180.0, 1e-15);  // plant.yaml's default plane limit
}
