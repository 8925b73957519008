// Issue 11: every config file goes through one validating reader, and the checks across files run at
// load (node::load_service_config). Each case copies the shipped config/ and changes one value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "dds/qos_config.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"

namespace {
namespace fs = std::filesystem;
using dive::config::ConfigError;

// The shipped config directory with the first `find` in `file` replaced by `replace`.
std::string config_with(const std::string& name, const std::string& file, const std::string& find,
                        const std::string& replace) {
  const fs::path dir = fs::temp_directory_path() / ("dive_config_cross_" + name);
  fs::remove_all(dir);
  fs::copy(DIVE_CONFIG_DIR, dir, fs::copy_options::recursive);
  std::ifstream in(dir / file);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(find);
  if (at == std::string::npos) throw std::logic_error("'" + find + "' not in " + file);
  s.replace(at, find.size(), replace);
  std::ofstream(dir / file, std::ios::trunc) << s;
  return dir.string();
}

std::string load_error(const std::string& dir) {
  try {
    (void)dive::node::load_service_config(dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The message starts "<dir>/<file>: <key>: " and lists what is allowed.
void expect_names(const std::string& msg, const std::string& dir, const std::string& file, const std::string& key,
                  const std::string& allowed) {
  EXPECT_EQ(msg.rfind(dir + "/" + file + ": " + key + ": ", 0), 0U) << msg;
  EXPECT_NE(msg.find("(allowed: " + allowed), std::string::npos) << msg;
}

TEST(ConfigAcrossFiles, ShippedConfigPassesEveryCheck) {
  const auto svc = dive::node::load_service_config(DIVE_CONFIG_DIR);
  // The one depth range: watchdog.yaml [-0.05, 300] m shrunk by its 0.05 m surface and 1 m deep target margins.
  EXPECT_DOUBLE_EQ(svc.autopilot.min_depth_m, 0.0);
  EXPECT_DOUBLE_EQ(svc.autopilot.max_depth_m, 299.0);
}

// A bad qos.yaml value now fails like any other file: ConfigError (exit 2), file, key, allowed values.
TEST(ConfigAcrossFiles, BadQosReliabilityNamesFileKeyAndAllowedValues) {
  const auto dir = config_with("reliability", "qos.yaml", "    reliability: reliable", "    reliability: sometimes");
  const auto msg = load_error(dir);
  expect_names(msg, dir, "qos.yaml", "profiles.state.reliability", "reliable, best_effort)");
  EXPECT_NE(msg.find("'sometimes'"), std::string::npos) << msg;
}

TEST(ConfigAcrossFiles, NegativeQosStrengthNamesTheRange) {
  const auto dir = config_with("strength", "qos.yaml", "strength: 10", "strength: -3");
  expect_names(load_error(dir), dir, "qos.yaml", "profiles.command_backup.strength", "an integer in [0, 2147483647])");
}

TEST(ConfigAcrossFiles, TypoInQosKeyListsTheKnownKeys) {
  const auto dir = config_with("typo", "qos.yaml", "deadline_s: 0.25", "deadlin_s: 0.25");
  const auto msg = load_error(dir);
  expect_names(msg, dir, "qos.yaml", "profiles.state.deadlin_s", "base, deadline_s, depth");
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}

// Ownership strengths: backup (10) < autopilot (20) < override (30), all exclusive.
TEST(ConfigAcrossFiles, BackupStrengthAboveTheAutopilotsIsRefused) {
  const auto dir = config_with("backup_strength", "qos.yaml", "strength: 10", "strength: 25");
  expect_names(load_error(dir), dir, "qos.yaml", "profiles.command_backup.strength", "< profiles.command.strength (20)");
}

TEST(ConfigAcrossFiles, OverrideStrengthBelowTheAutopilotsIsRefused) {
  const auto dir = config_with("override_strength", "qos.yaml", "strength: 30", "strength: 15");
  expect_names(load_error(dir), dir, "qos.yaml", "profiles.command_override.strength", "> profiles.command.strength (20)");
}

TEST(ConfigAcrossFiles, EqualStrengthsAreRefused) {
  const auto dir = config_with("equal_strength", "qos.yaml", "strength: 30", "strength: 20");
  expect_names(load_error(dir), dir, "qos.yaml", "profiles.command_override.strength", "> profiles.command.strength (20)");
}

TEST(ConfigAcrossFiles, MixedCommandOwnershipIsRefused) {
  auto qos = dive::dds::load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
  qos.at("command_backup").ownership = dive::dds::Ownership::Shared;
  try {
    dive::node::check_command_strengths(qos, "cfg");
    FAIL();
  } catch (const ConfigError& e) {
    expect_names(e.what(), "cfg", "qos.yaml", "profiles.command_backup.ownership", "as profiles.command.ownership (exclusive)");
  }
}

// All three shared is sequenced lockstep (docs/determinism.md): accepted, and what the plant reads it as.
TEST(ConfigAcrossFiles, AllSharedCommandOwnershipIsSequencedLockstep) {
  auto qos = dive::dds::load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
  EXPECT_FALSE(dive::node::sequenced_lockstep(qos));
  for (const char* name : {"command", "command_backup", "command_override"})
    qos.at(name).ownership = dive::dds::Ownership::Shared;
  EXPECT_NO_THROW(dive::node::check_command_strengths(qos, "cfg"));
  EXPECT_TRUE(dive::node::sequenced_lockstep(qos));
}

// Plant step against the 10 ms noise hold: whole multiples and whole fractions only.
TEST(ConfigAcrossFiles, PlantStepMustBeAWholeMultipleOrFractionOfTheNoiseHold) {
  dive::model::DisturbanceParams d;
  d.noise_sample_time_s = 0.01;
  dive::node::PlantServiceParams p;
  for (double ok_hz : {1000.0, 200.0, 100.0, 50.0, 25.0, 20.0, 10.0, 1.0}) {  // 1, 5, 10, 20, 40, 50, 100 ms, 1 s
    p.rate_hz = ok_hz;
    EXPECT_NO_THROW(dive::node::check_plant_step(p, d, "cfg")) << ok_hz;
  }
  for (double bad_hz : {30.0, 60.0, 150.0, 40.0 / 3.0}) {  // 33.3, 16.7, 6.67, 75 ms
    p.rate_hz = bad_hz;
    try {
      dive::node::check_plant_step(p, d, "cfg");
      ADD_FAILURE() << bad_hz << " Hz accepted";
    } catch (const ConfigError& e) {
      expect_names(e.what(), "cfg", "services.yaml", "plant.rate_hz", "a rate whose step is n or 1/n times");
    }
  }
}

TEST(ConfigAcrossFiles, PlantRateAgainstTheNoiseHoldRunsAtLoad) {
  const auto dir = config_with("rate", "services.yaml", "rate_hz: 50.0", "rate_hz: 30.0");
  expect_names(load_error(dir), dir, "services.yaml", "plant.rate_hz", "a rate whose step is n or 1/n times");
}

// Watchdog deadlines against the QoS deadlines of the topics it judges.
TEST(ConfigAcrossFiles, StatusDeadlineShorterThanTheQosDeadlineIsRefused) {
  const auto dir = config_with("status_deadline", "watchdog.yaml", "status_deadline_s: 0.25", "status_deadline_s: 0.1");
  expect_names(load_error(dir), dir, "watchdog.yaml", "detectors.status_deadline_s",
               ">= qos.yaml profiles.autopilot_status.deadline_s (0.25 s)");
}

TEST(ConfigAcrossFiles, StateTimeoutShorterThanTheQosDeadlineIsRefused) {
  const auto dir = config_with("state_timeout", "watchdog.yaml", "state_timeout_s: 2.0", "state_timeout_s: 0.2");
  expect_names(load_error(dir), dir, "watchdog.yaml", "detectors.state_timeout_s",
               ">= qos.yaml profiles.state.deadline_s (0.25 s)");
}

TEST(ConfigAcrossFiles, EqualDeadlinesPassAndAnInfiniteQosDeadlineIsRefused) {
  auto qos = dive::dds::load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
  dive::supervision::SupervisorParams w;
  w.status_deadline_s = qos.at("autopilot_status").deadline_s;
  w.state_timeout_s = qos.at("state").deadline_s;
  EXPECT_NO_THROW(dive::node::check_watchdog_deadlines(w, qos, "cfg"));
  qos.at("autopilot_status").deadline_s = 0.0;
  try {
    dive::node::check_watchdog_deadlines(w, qos, "cfg");
    FAIL();
  } catch (const ConfigError& e) {
    expect_names(e.what(), "cfg", "qos.yaml", "profiles.autopilot_status.deadline_s", "a finite deadline in (0, 0.25] s)");
  }
}

// One plane limit: plant.yaml's, used by the law and the backup; the keys that duplicated it are gone.
TEST(ConfigAcrossFiles, ThePlantsPlaneLimitIsTheOnlyOne) {
  const auto dir = config_with("plane_limit", "plant.yaml", "plane_limit_deg: 30.0", "plane_limit_deg: 25.0");
  EXPECT_DOUBLE_EQ(dive::config::load_sim_config(dir).autopilot.plane_limit_deg, 25.0);
  EXPECT_NEAR(dive::config::load_watchdog_config(dir).backup.plane_limit_rad, 25.0 * std::numbers::pi / 180.0, 1e-15);
}

TEST(ConfigAcrossFiles, DuplicatePlaneLimitKeysAreRefusedWithWhereTheyLiveNow) {
  const auto ap = config_with("ap_plane_limit", "autopilot.yaml", "  gamma:", "  plane_limit_deg: 30.0\n  gamma:");
  EXPECT_NE(load_error(ap).find("autopilot.yaml: autopilot.plane_limit_deg: this key was removed: the one plane limit "
                                "is plant.yaml 'plant.plane_limit_deg'"),
            std::string::npos)
      << load_error(ap);
  const auto wd = config_with("wd_plane_limit", "watchdog.yaml", "  design_dt_s:", "  plane_limit_deg: 30.0\n  design_dt_s:");
  EXPECT_NE(load_error(wd).find("watchdog.yaml: backup.plane_limit_deg: this key was removed"), std::string::npos)
      << load_error(wd);
}

TEST(ConfigAcrossFiles, SafePlaneAngleBeyondThePlaneLimitIsRefused) {
  const auto dir = config_with("safe_bow", "services.yaml", "safe_bow_deg: 0.0", "safe_bow_deg: 35.0");
  expect_names(load_error(dir), dir, "services.yaml", "plant.safe_bow_deg", "[-30, 30] deg, plant.yaml plant.plane_limit_deg)");
}

// One max depth: the watchdog's operating limit; the autopilot's accepted range derives from it.
TEST(ConfigAcrossFiles, TheAutopilotsDepthRangeFollowsTheWatchdogsLimits) {
  const auto dir = config_with("max_depth", "watchdog.yaml", "max_depth_m: 300.0", "max_depth_m: 200.0");
  const auto svc = dive::node::load_service_config(dir);
  EXPECT_DOUBLE_EQ(svc.autopilot.max_depth_m, 199.0);  // 200 m less the 1 m target margin
  EXPECT_DOUBLE_EQ(svc.autopilot.min_depth_m, 0.0);
}

TEST(ConfigAcrossFiles, AnAutopilotDepthKeyInServicesYamlIsRefused) {
  const auto dir = config_with("ap_max_depth", "services.yaml", "  max_depth_rate_mps:", "  max_depth_m: 250.0\n  max_depth_rate_mps:");
  const auto msg = load_error(dir);
  EXPECT_EQ(msg.rfind(dir + "/services.yaml: autopilot.max_depth_m: this key was removed: the one depth range is "
                            "watchdog.yaml",
                      0),
            0U)
      << msg;
}

// The lockstep back-pressure bounds a reader's lag only inside the state writer's history (4096).
TEST(ConfigAcrossFiles, AnAckPeriodBeyondTheStateHistoryIsRefused) {
  const auto dir = config_with("ack_period", "services.yaml", "lockstep_ack_period_steps: 256",
                               "lockstep_ack_period_steps: 4096");
  expect_names(load_error(dir), dir, "services.yaml", "plant.lockstep_ack_period_steps",
               "< qos.yaml profiles.state.writer_depth (4096)");
}

// Held longer than half the watchdog's 0.25 s status deadline, a state would make the autopilot look late.
TEST(ConfigAcrossFiles, AnAckTimeoutNearTheStatusDeadlineIsRefused) {
  const auto dir = config_with("ack_timeout", "services.yaml", "lockstep_ack_timeout_s: 0.1",
                               "lockstep_ack_timeout_s: 0.2");
  expect_names(load_error(dir), dir, "services.yaml", "plant.lockstep_ack_timeout_s",
               "< half of watchdog.yaml detectors.status_deadline_s (0.125 s)");
}

// A surfacing is a target: the shallowest lies surface_target_margin_m below the -0.05 m limit.
TEST(ConfigAcrossFiles, TheSurfaceMarginSetsTheShallowestTarget) {
  const auto dir = config_with("surface", "watchdog.yaml", "surface_target_margin_m: 0.05", "surface_target_margin_m: 1.05");
  EXPECT_NEAR(dive::node::load_service_config(dir).autopilot.min_depth_m, 1.0, 1e-12);
}

TEST(ConfigAcrossFiles, AMarginThatLeavesNoRangeIsRefused) {
  // [-0.05, 1] m shrunk by the 0.05 m surface margin and the 1 m deep one is the single depth 0 m: no range.
  const auto dir = config_with("no_range", "watchdog.yaml", "max_depth_m: 300.0", "max_depth_m: 1.0");
  expect_names(load_error(dir), dir, "watchdog.yaml", "operating_limits.target_margin_m", "< max_depth_m - min_depth_m");
}

}  // namespace
