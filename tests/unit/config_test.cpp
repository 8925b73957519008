#include <gtest/gtest.h>

#include <cmath>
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

// Relative closeness: the SI figures in plant.yaml must give back the paper's to round-off.
::testing::AssertionResult near_relative(double got, double want, double rel) {
  if (std::abs(got - want) <= rel * std::abs(want)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << got << " is not " << want << " to " << rel << " relative";
}
constexpr double kPaperFigureRel = 1e-9;
}  // namespace

TEST(Config, ShippedFilesLoadWithThePapersValues) {
  const auto cfg = load_sim_config(DIVE_CONFIG_DIR);
  EXPECT_DOUBLE_EQ(cfg.plant.length_ft, 286.0);
  EXPECT_DOUBLE_EQ(cfg.autopilot.gamma, 1000.0);
  EXPECT_DOUBLE_EQ(cfg.scenario.uncertainty_au, 1.6);
  EXPECT_DOUBLE_EQ(cfg.autopilot.mu_bounds.upper, 20.0);
}

// plant.yaml is SI; the model keeps Lee & Singh's Appendix 1 figures in ft, slug, slug ft/s^2.
TEST(Config, ShippedSiPlantGivesThePapersImperialFigures) {
  const auto cfg = load_sim_config(DIVE_CONFIG_DIR);
  EXPECT_TRUE(near_relative(cfg.plant.length_ft, 286.0, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.plant.speed_ftps, 8.43, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.plant.mass_slug, 1.52e5, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.plant.rho_slugpft3, 2.0, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.plant.gravity_ftps2, 32.2, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.plant.zg_minus_zb_ft, -1.5, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.disturbance.force_std_per_scale, 3000.0, kPaperFigureRel));
  EXPECT_TRUE(near_relative(cfg.disturbance.moment_std_per_scale, 3000.0, kPaperFigureRel));
  // Non-dimensional coefficients are read as they are.
  EXPECT_DOUBLE_EQ(cfg.plant.iy_nd, 5.6867e-4);
  EXPECT_DOUBLE_EQ(cfg.plant.coeff.z_w, -0.0110);
}

// Stronger than the above, and what keeps every paper table bit for bit what it was in ft: the shipped
// SI values were picked to convert to the very doubles of the built-in defaults (the paper's figures).
TEST(Config, ShippedSiPlantConvertsToExactlyTheBuiltInDefaults) {
  const auto cfg = load_sim_config(DIVE_CONFIG_DIR);
  const dive::model::PlantParams paper;
  const dive::model::DisturbanceParams paper_sea;
  EXPECT_EQ(cfg.plant.length_ft, paper.length_ft);
  EXPECT_EQ(cfg.plant.speed_ftps, paper.speed_ftps);
  EXPECT_EQ(cfg.plant.mass_slug, paper.mass_slug);
  EXPECT_EQ(cfg.plant.rho_slugpft3, paper.rho_slugpft3);
  EXPECT_EQ(cfg.plant.gravity_ftps2, paper.gravity_ftps2);
  EXPECT_EQ(cfg.plant.zg_minus_zb_ft, paper.zg_minus_zb_ft);
  EXPECT_EQ(cfg.disturbance.force_std_per_scale, paper_sea.force_std_per_scale);
  EXPECT_EQ(cfg.disturbance.moment_std_per_scale, paper_sea.moment_std_per_scale);
}

// Round SI figures, converted by hand from the definitions (1 ft = 0.3048 m, 1 lbf = 4.4482216152605 N,
// 1 slug = 1 lbf s^2/ft), so the test does not lean on the loader's own constants.
TEST(Config, SiPlantValuesAreConvertedToTheModelsUnits) {
  const auto cfg = load_sim_config(write_config("si", "plant:\n  length_m: 100\n  speed_mps: 3\n  mass_kg: 1.0e6\n"
                                                      "  density_kgpm3: 1025\n  gravity_mps2: 9.80665\n"
                                                      "  zg_minus_zb_m: -0.5\n"
                                                      "disturbance:\n  force_std_per_scale_n: 1000\n"
                                                      "  moment_std_per_scale_nm: 2000\n",
                                                ""));
  const double ft_m = 0.3048, lbf_n = 4.4482216152605, slug_kg = lbf_n / ft_m;
  EXPECT_TRUE(near_relative(cfg.plant.length_ft, 100.0 / ft_m, 1e-12));
  EXPECT_TRUE(near_relative(cfg.plant.speed_ftps, 3.0 / ft_m, 1e-12));
  EXPECT_TRUE(near_relative(cfg.plant.mass_slug, 1.0e6 / slug_kg, 1e-12));
  EXPECT_TRUE(near_relative(cfg.plant.rho_slugpft3, 1025.0 * ft_m * ft_m * ft_m / slug_kg, 1e-12));
  EXPECT_NEAR(cfg.plant.rho_slugpft3, 1.9888, 1e-4);  // sea water's 1025 kg/m^3 is about the paper's 2 slug/ft^3
  EXPECT_TRUE(near_relative(cfg.plant.gravity_ftps2, 9.80665 / ft_m, 1e-12));
  EXPECT_NEAR(cfg.plant.gravity_ftps2, 32.174, 1e-3);  // standard gravity in ft/s^2
  EXPECT_TRUE(near_relative(cfg.plant.zg_minus_zb_ft, -0.5 / ft_m, 1e-12));
  EXPECT_TRUE(near_relative(cfg.disturbance.force_std_per_scale, 1000.0 / lbf_n, 1e-12));
  EXPECT_TRUE(near_relative(cfg.disturbance.moment_std_per_scale, 2000.0 / (lbf_n * ft_m), 1e-12));
}

TEST(Config, SiPlantRangeIsInSi) {
  const auto msg = error_of(write_config("si_range", "plant:\n  length_m: 1000\n", ""));
  EXPECT_NE(msg.find("plant.length_m: 1000 m is out of range (allowed: [0.3, 600] m)"), std::string::npos) << msg;
}

// An old plant.yaml must not fall back to defaults silently: each imperial key names its SI successor.
TEST(Config, ImperialPlantKeysAreRefusedWithTheirSiName) {
  struct Moved {
    const char* yaml;
    const char* old_path;
    const char* new_key;
  };
  const Moved moved[] = {
      {"plant:\n  length_ft: 286.0\n", "plant.length_ft", "length_m"},
      {"plant:\n  speed_ftps: 8.43\n", "plant.speed_ftps", "speed_mps"},
      {"plant:\n  mass_slug: 1.52e5\n", "plant.mass_slug", "mass_kg"},
      {"plant:\n  rho_slugpft3: 2.0\n", "plant.rho_slugpft3", "density_kgpm3"},
      {"plant:\n  gravity_ftps2: 32.2\n", "plant.gravity_ftps2", "gravity_mps2"},
      {"plant:\n  zg_minus_zb_ft: -1.5\n", "plant.zg_minus_zb_ft", "zg_minus_zb_m"},
      {"disturbance:\n  force_std_per_scale: 3000\n", "disturbance.force_std_per_scale", "force_std_per_scale_n"},
      {"disturbance:\n  moment_std_per_scale: 3000\n", "disturbance.moment_std_per_scale", "moment_std_per_scale_nm"},
  };
  int i = 0;
  for (const auto& m : moved) {
    const auto msg = error_of(write_config("imperial_" + std::to_string(i++), m.yaml, ""));
    const std::string expected =
        std::string(m.old_path) + ": this key was removed: config files are in SI: use " + m.new_key;
    EXPECT_NE(msg.find(expected), std::string::npos) << msg;
  }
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
  const auto msg = error_of(write_config("unknown", "plant:\n  lenght_m: 300\n", ""));
  EXPECT_NE(msg.find("plant.lenght_m"), std::string::npos) << msg;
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
  // 4448.2216152605 N is 1000 lbf (= slug ft/s^2); -1355.8179483314004 N m is -1000 lbf ft.
  std::ofstream(path) << "gusts:\n  - {start_s: 60, duration_s: 30, force_z_n: 4448.2216152605, "
                         "moment_m_nm: -1355.8179483314004}\n"
                         "sensor: {depth_noise_std_m: 0.3048, pitch_noise_std_deg: 45, dropout_probability: 0.01}\n";
  const auto env = dive::config::load_environment(path.string());
  ASSERT_EQ(env.gusts.size(), 1u);
  EXPECT_DOUBLE_EQ(env.gusts[0].start_s, 60.0);
  EXPECT_TRUE(near_relative(env.gusts[0].force_z, 1000.0, 1e-12));
  EXPECT_TRUE(near_relative(env.gusts[0].moment_m, -1000.0, 1e-12));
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

TEST(EnvironmentConfig, ImperialGustKeysAreRefusedWithTheirSiName) {
  const auto force = environment_error("force_z", "gusts:\n  - {start_s: 1, duration_s: 2, force_z: 8000}\n");
  EXPECT_NE(force.find("gusts[0].force_z: this key was removed: config files are in SI: use force_z_n"),
            std::string::npos)
      << force;
  const auto moment = environment_error("moment_m", "gusts:\n  - {start_s: 1, duration_s: 2, moment_m: 2.0e5}\n");
  EXPECT_NE(moment.find("gusts[0].moment_m: this key was removed: config files are in SI: use moment_m_nm"),
            std::string::npos)
      << moment;
}

// Every file reads through ParamReader, so every bad value reads "<file>: <key>: <why> (allowed: ...)".
TEST(ParamReaderFormat, OutOfRangeNamesFileKeyValueAndAllowedRangeWithTheLine) {
  const auto msg = error_of(write_config("format", "plant:\n  length_m: 87.1728\n  plane_limit_deg: 120\n", ""));
  const auto file = std::filesystem::temp_directory_path() / "dive_config_test_format" / "plant.yaml";
  EXPECT_EQ(msg, file.string() + ": plant.plane_limit_deg: 120 deg is out of range (allowed: [0.1, 90] deg) [line 3]");
}

TEST(ParamReaderFormat, UnknownKeyListsTheKnownOnes) {
  const auto msg = error_of(write_config("unknown_list", "disturbance:\n  scael: 1\n", ""));
  EXPECT_NE(msg.find("disturbance.scael: unknown key (allowed: filter_pole_radps, force_std_per_scale_n, "
                     "moment_std_per_scale_nm, noise_sample_time_s, scale, seed)"),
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
