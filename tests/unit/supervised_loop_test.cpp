// The batch supervised loop (sim/supervised_loop.hpp) on the shipped config: the watchdog's logic hands
// the planes to a healthy law after recovery_s and keeps them there in calm water (paper Table 3), takes
// them within its detectors' holds from a law that fails, and its backup then holds the depth.
#include <gtest/gtest.h>

#include "config/config_error.hpp"
#include "config/supervised_config.hpp"
#include "model/units.hpp"
#include "sim/supervised_loop.hpp"

namespace {

using dive::sim::DepthCommand;
using dive::sim::LawFault;
using dive::sim::SupervisedScenario;
using dive::supervision::Mode;
using dive::supervision::Reason;

const dive::sim::SupervisedSetup& setup() {
  static const auto s = dive::config::load_supervised_setup(DIVE_CONFIG_DIR);
  return s;
}

std::size_t index(Mode m) { return static_cast<std::size_t>(m); }

TEST(SettledError, CountsFromSettleAfterEachCommand) {
  const std::vector<DepthCommand> commands{{0.0, 10.0}, {300.0, 20.0}};
  EXPECT_LT(dive::sim::settled_error_m(commands, 199.9, 12.0, 200.0), 0.0);
  EXPECT_DOUBLE_EQ(dive::sim::settled_error_m(commands, 250.0, 10.5, 200.0), 0.5);
  EXPECT_LT(dive::sim::settled_error_m(commands, 350.0, 10.0, 200.0), 0.0);  // the new command's window is not open
  EXPECT_DOUBLE_EQ(dive::sim::settled_error_m(commands, 550.0, 19.0, 200.0), 1.0);
}

TEST(SupervisedProfile, ExpandsThePeriodicCommandsOverTheRun) {
  const auto sc = dive::config::load_supervised_profile(std::string(DIVE_CONFIG_DIR) + "/profiles/sea-1x.yaml", 1200.0);
  EXPECT_DOUBLE_EQ(sc.initial_depth_m, 20.0);
  ASSERT_EQ(sc.commands.size(), 4u);  // 0 and 300 s, repeated every 600 s
  EXPECT_DOUBLE_EQ(sc.commands[2].at_s, 600.0);
  EXPECT_DOUBLE_EQ(sc.commands[3].depth_m, 20.0);
}

TEST(SupervisedProfile, RefusesWhatTheBatchLoopDoesNotFly) {
  EXPECT_THROW(dive::config::load_supervised_profile(std::string(DIVE_CONFIG_DIR) + "/profiles/faults.yaml", 600.0),
               dive::config::ConfigError);
}

// Paper Table 3, 30 ft from rest at the surface, au = 1.6, no sea: Ts = 120.2977 s once the law flies.
TEST(SupervisedLoop, CalmTable3StaysNominalAfterTheStartUpHandOver) {
  SupervisedScenario sc;
  sc.commands = {{0.0, dive::model::m_from_ft(30.0)}};
  sc.duration_s = 300.0;
  const double paper_ts_s = 120.2977, band_m = 0.02 * dive::model::m_from_ft(30.0);
  // Settled from Ts after the hand-over (the law starts its reference when it gets the planes).
  sc.settle_after_s = setup().supervisor.recovery_s + paper_ts_s + 1.0;
  const auto r = dive::sim::run_supervised(setup(), sc);
  const double step_s = setup().services.plant_step_s;
  ASSERT_TRUE(r.handed_over);
  EXPECT_NEAR(r.handover_s, setup().supervisor.recovery_s, 2.0 * step_s);  // healthy from the first sample
  EXPECT_FALSE(r.fell_back);
  EXPECT_EQ(r.final_mode, Mode::Nominal);
  ASSERT_EQ(r.changes.size(), 2u);  // BACKUP at start-up, NOMINAL after recovery_s: nothing else
  EXPECT_EQ(r.changes[1].reason, Reason::Recovered);
  EXPECT_NEAR(r.time_in_mode_s[index(Mode::Backup)], setup().supervisor.recovery_s, 2.0 * step_s);
  EXPECT_DOUBLE_EQ(r.time_in_mode_s[index(Mode::Safe)], 0.0);
  EXPECT_LT(r.max_settled_error_m, band_m);  // inside the paper's 2 % band
  EXPECT_LT(r.max_envelope_error_m, setup().supervisor.tracking_clear_m);
  EXPECT_LT(r.max_prediction_error, setup().supervisor.prediction_error_clear);
}

// A law whose output goes NaN mid-dive: the non-finite detector has no hold, so BACKUP comes with the first
// status that says so (one plant step later), and the backup takes the vehicle on to the target and holds
// it there within its design depth error.
TEST(SupervisedLoop, NonFiniteLawFallsBackAtOnceAndTheBackupHoldsDepth) {
  SupervisedScenario sc;
  sc.initial_depth_m = 20.0;
  sc.commands = {{0.0, 29.144}};
  sc.duration_s = 600.0;
  sc.settle_after_s = 400.0;
  sc.fault = LawFault::NonFinite;
  sc.fault_at_s = 40.0;
  const auto r = dive::sim::run_supervised(setup(), sc);
  const double step_s = setup().services.plant_step_s;
  ASSERT_TRUE(r.fell_back);
  EXPECT_EQ(r.first_fallback_reason, Reason::NonFinite);
  EXPECT_GE(r.first_fallback_s, sc.fault_at_s);
  EXPECT_LE(r.first_fallback_s, sc.fault_at_s + 2.0 * step_s);
  EXPECT_EQ(r.final_mode, Mode::Backup);  // never handed back to a law that stays NaN
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.max_settled_error_m, dive::model::m_from_ft(setup().backup.max_depth_error_ft));
  EXPECT_NEAR(r.time_in_mode_s[index(Mode::Backup)],
              setup().supervisor.recovery_s + (sc.duration_s - r.first_fallback_s), 2.0 * step_s);
}

// A law frozen mid-dive (its command and status stop changing, its status still says healthy): only the
// tracking envelope can see it. It trips once |h - h_model| has exceeded tracking_envelope_m for
// tracking_hold_s, and the backup brings the vehicle to the target.
TEST(SupervisedLoop, FrozenLawIsCaughtByTheTrackingEnvelope) {
  SupervisedScenario sc;
  sc.initial_depth_m = 20.0;
  sc.commands = {{0.0, 29.144}};
  sc.duration_s = 600.0;
  sc.settle_after_s = 500.0;
  sc.fault = LawFault::Frozen;
  sc.fault_at_s = 40.0;
  const auto r = dive::sim::run_supervised(setup(), sc);
  ASSERT_TRUE(r.fell_back);
  EXPECT_EQ(r.first_fallback_reason, Reason::TrackingError);
  EXPECT_GE(r.first_fallback_s, sc.fault_at_s + setup().supervisor.tracking_hold_s);
  EXPECT_GE(r.max_envelope_error_m, setup().supervisor.tracking_envelope_m);
  EXPECT_TRUE(r.finite);
  EXPECT_LT(r.max_settled_error_m, dive::model::m_from_ft(setup().backup.max_depth_error_ft));
}

TEST(SupervisedLoop, DeterministicPerSeed) {
  SupervisedScenario sc;
  sc.initial_depth_m = 20.0;
  sc.commands = {{0.0, 29.144}};
  sc.duration_s = 60.0;
  sc.sea_scale = 5.0;
  sc.seed = 7;
  const auto a = dive::sim::run_supervised(setup(), sc);
  const auto b = dive::sim::run_supervised(setup(), sc);
  EXPECT_EQ(a.max_pitch_deg, b.max_pitch_deg);
  EXPECT_EQ(a.max_envelope_error_m, b.max_envelope_error_m);
  EXPECT_EQ(a.handover_s, b.handover_s);
  sc.seed = 8;
  const auto c = dive::sim::run_supervised(setup(), sc);
  EXPECT_NE(a.max_pitch_deg, c.max_pitch_deg);  // another sea
}

}  // namespace
