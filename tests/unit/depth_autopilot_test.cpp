// DepthAutopilot: the chain measurement -> filter -> sample clock -> generator -> L1 that
// dive-autopilot and dive-sim both fly. One test per rule of the chain; the flight itself against the
// paper's tables is paper_tables_test (run_scenario flies this class).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "control/depth_autopilot.hpp"
#include "model/dive_plane_model.hpp"
#include "model/units.hpp"
#include "sim/closed_loop.hpp"

using dive::control::DepthAutopilot;
using dive::control::Vector2;
using dive::model::kRadPerDeg;
using dive::model::PlaneAngles;
using dive::model::PlantState;
using V = dive::control::SampleClock::Verdict;

namespace {
constexpr double kStepS = 0.02;  // the plant's 50 Hz step

DepthAutopilot make_autopilot(const dive::sim::SimConfig& cfg = {}) {
  const dive::model::DivePlaneModel plant(cfg.plant);
  return DepthAutopilot(dive::sim::depth_autopilot_params(cfg, {}),
                        dive::sim::design_input_matrix(plant, cfg.scenario.uncertainty_au));
}

PlantState at_depth(double depth_ft) {
  PlantState s;
  s.depth_ft = depth_ft;
  return s;
}
}  // namespace

// At rest on its own depth with no mission, the law asks for nothing.
TEST(DepthAutopilot, AllZeroCase) {
  auto ap = make_autopilot();
  for (int k = 0; k < 500; ++k) {
    const auto out = ap.update({PlantState{}, k * kStepS, PlaneAngles{}});
    EXPECT_EQ(out.tick.verdict, k == 0 ? V::First : V::Step);
    EXPECT_NEAR(out.command_deg(0), 0.0, 1e-12);
    EXPECT_NEAR(out.command_deg(1), 0.0, 1e-12);
    EXPECT_NEAR(out.reference_ft, 0.0, 1e-12);
  }
  ASSERT_TRUE(ap.target_ft());
  EXPECT_EQ(*ap.target_ft(), 0.0);
}

// The first sample initialises at the vehicle: the command is the planes it applies (bumpless),
// and without a mission the target is the depth it is at.
TEST(DepthAutopilot, FirstSampleStartsFromTheAppliedPlanesAndHoldsDepth) {
  auto ap = make_autopilot();
  const PlaneAngles applied{5.0 * kRadPerDeg, -2.0 * kRadPerDeg};
  const auto out = ap.update({at_depth(42.0), 7.0, applied});
  EXPECT_EQ(out.tick.verdict, V::First);
  EXPECT_NEAR(out.command_deg(0), 5.0, 1e-12);
  EXPECT_NEAR(out.command_deg(1), -2.0, 1e-12);
  EXPECT_NEAR(out.command.bow_rad, applied.bow_rad, 1e-15);
  EXPECT_EQ(out.reference_ft, 42.0);
  ASSERT_TRUE(ap.target_ft());
  EXPECT_EQ(*ap.target_ft(), 42.0);
}

// A mission set before the first sample is kept (not replaced by "hold depth").
TEST(DepthAutopilot, MissionBeforeTheFirstSampleIsKept) {
  auto ap = make_autopilot();
  ap.set_target(10.0, 0.0);
  ap.update({PlantState{}, 0.0, PlaneAngles{}});
  EXPECT_EQ(*ap.target_ft(), 10.0);
  // The generator's 4th-order reference leaves 0 toward the mission's 10 ft.
  for (int k = 1; k <= 500; ++k) ap.update({PlantState{}, k * kStepS, PlaneAngles{}});
  EXPECT_GT(ap.reference_ft(), 0.0);
  EXPECT_LT(ap.reference_ft(), 10.0);
}

// A repeated sample (a lockstep republish) is answered with the held command; nothing integrates.
TEST(DepthAutopilot, RepeatAnswersTheHeldCommand) {
  auto ap = make_autopilot();
  ap.set_target(10.0, 0.0);
  for (int k = 0; k <= 100; ++k) ap.update({PlantState{}, k * kStepS, PlaneAngles{}});
  const Vector2 held = ap.law_status().command_deg;
  const double reference = ap.reference_ft();
  const auto out = ap.update({PlantState{}, 100 * kStepS, PlaneAngles{}});
  EXPECT_EQ(out.tick.verdict, V::Repeat);
  EXPECT_EQ(out.command_deg, held);
  EXPECT_EQ(ap.reference_ft(), reference);
}

// A gap longer than max_dt_s is not integrated over: the held command answers it.
TEST(DepthAutopilot, GapIsNotIntegrated) {
  auto ap = make_autopilot();
  ap.set_target(10.0, 0.0);
  for (int k = 0; k <= 100; ++k) ap.update({PlantState{}, k * kStepS, PlaneAngles{}});
  const Vector2 held = ap.law_status().command_deg;
  const double reference = ap.reference_ft();
  const auto out = ap.update({PlantState{}, 100 * kStepS + 5.0, PlaneAngles{}});
  EXPECT_EQ(out.tick.verdict, V::Gap);
  EXPECT_EQ(out.command_deg, held);
  EXPECT_EQ(ap.reference_ft(), reference);
}

// Vehicle time going back (a restarted plant) re-initialises at the vehicle; the mission stays.
TEST(DepthAutopilot, TimeResetReinitialisesAndKeepsTheMission) {
  auto ap = make_autopilot();
  ap.set_target(10.0, 0.0);
  for (int k = 0; k <= 100; ++k) ap.update({PlantState{}, k * kStepS, PlaneAngles{}});
  const PlaneAngles applied{1.0 * kRadPerDeg, 0.5 * kRadPerDeg};
  const auto out = ap.update({at_depth(3.0), 0.0, applied});
  EXPECT_EQ(out.tick.verdict, V::Reset);
  EXPECT_EQ(ap.time_resets(), 1u);
  EXPECT_NEAR(out.command_deg(0), 1.0, 1e-12);
  EXPECT_NEAR(out.command_deg(1), 0.5, 1e-12);
  EXPECT_EQ(out.reference_ft, 3.0);
  EXPECT_EQ(*ap.target_ft(), 10.0);
}

// While the backup drives, the generator restarts every sample at h + 2 zeta h'/omega (no asked
// acceleration at the vehicle's motion); the law starts each step from the applied planes
// (L1Autopilot::set_command, tested in l1_autopilot_test).
TEST(DepthAutopilot, TrackingTheBackupFollowsTheVehicle) {
  auto ap = make_autopilot();
  ap.set_target(10.0, 0.0);
  PlantState s = at_depth(20.0);
  s.heave_ftps = 0.5;  // level pitch: depth rate = heave
  ap.update({s, 0.0, PlaneAngles{}});
  ap.track_applied(true);
  const PlaneAngles applied{4.0 * kRadPerDeg, -1.0 * kRadPerDeg};
  const auto out = ap.update({s, kStepS, applied});
  const dive::control::L1Params law;  // zeta1 = 1, omega1 = 0.1 rad/s
  EXPECT_EQ(out.tick.verdict, V::Step);
  EXPECT_NEAR(out.reference_ft, 20.0 + 2.0 * law.zeta1 * 0.5 / law.omega1_radps, 1e-12);
  EXPECT_TRUE(ap.tracking_applied());
}

// reset(): the next sample initialises as the first, whatever its time.
TEST(DepthAutopilot, ResetMakesTheNextSampleFirst) {
  auto ap = make_autopilot();
  ap.update({PlantState{}, 0.0, PlaneAngles{}});
  ap.update({PlantState{}, kStepS, PlaneAngles{}});
  ap.reset();
  EXPECT_EQ(ap.update({PlantState{}, 2 * kStepS, PlaneAngles{}}).tick.verdict, V::First);
}

// The measurement the law sees: depth rate h' = w cos(theta) - U sin(theta), angles in degrees.
TEST(DepthAutopilot, ControllerStateFromThePlantState) {
  PlantState s{1.0, 0.1, 0.02, 30.0};
  const auto x = dive::control::controller_state(s, 8.43);
  EXPECT_DOUBLE_EQ(x(0), 30.0);
  EXPECT_NEAR(x(1), 0.1 * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(x(2), std::cos(0.1) - 8.43 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(x(3), 0.02 * 180.0 / M_PI, 1e-12);
}

// Issue 13, estimator kind none: the law sees the measurement, bit for bit what it saw before the
// estimator choice existed (then: the measurement low-pass at its default time constants of 0).
TEST(DepthAutopilot, NoEstimatorIsTheOldZeroTimeConstantLowPassBitForBit) {
  dive::sim::SimConfig none_cfg, old_cfg;
  old_cfg.estimator.kind = dive::control::EstimatorKind::LowPass;  // taus 0: the old default path
  auto none = make_autopilot(none_cfg), old = make_autopilot(old_cfg);
  none.set_target(10.0, 0.0);
  old.set_target(10.0, 0.0);
  PlantState s = at_depth(0.0);
  for (int k = 0; k < 3000; ++k) {
    s.depth_ft = 0.3 * std::sin(0.7 * k);  // noise-like, so any filtering would show
    s.pitch_rad = 0.001 * std::cos(1.3 * k);
    const double t = (k == 1500 ? k - 1 : k) * kStepS;  // one repeated sample
    const auto a = none.update({s, t, PlaneAngles{}});
    const auto b = old.update({s, t, PlaneAngles{}});
    ASSERT_EQ(a.command_deg, b.command_deg) << k;
  }
}

namespace {
dive::sim::SimConfig kalman_config() {
  dive::sim::SimConfig cfg;
  auto& k = cfg.estimator.kalman;
  cfg.estimator.kind = dive::control::EstimatorKind::Kalman;
  k.depth_noise_std_ft = 0.16;
  k.pitch_noise_std_rad = 1e-3;
  k.heave_noise_std_ftps = 0.03;
  k.pitch_rate_noise_std_radps = 3e-4;
  k.heave_accel_density = 1e-4;
  k.pitch_accel_density = 1e-8;
  return cfg;
}
const dive::control::VehicleEstimator::Filter& kalman_of(const DepthAutopilot& ap) {
  return ap.estimator().kalman()->filter();
}
}  // namespace

// A lockstep republish is the same measurement again: the Kalman filter takes it once.
TEST(DepthAutopilot, RepeatIsNotFedToTheKalmanFilterTwice) {
  auto ap = make_autopilot(kalman_config());
  for (int k = 0; k <= 100; ++k) ap.update({at_depth(20.0), k * kStepS, PlaneAngles{}});
  const auto state = kalman_of(ap).state();
  const auto covariance = kalman_of(ap).covariance();
  EXPECT_EQ(ap.update({at_depth(25.0), 100 * kStepS, PlaneAngles{}}).tick.verdict, V::Repeat);
  EXPECT_EQ(kalman_of(ap).state(), state);
  EXPECT_EQ(kalman_of(ap).covariance(), covariance);
}

// The filter predicts with the planes the vehicle reports as applied (whoever commanded them): at rest
// with 10 deg of stern applied the estimate pitches the way B0 says, with none applied it stays level.
TEST(DepthAutopilot, KalmanPredictsWithTheAppliedPlanes) {
  auto with_planes = make_autopilot(kalman_config()), without = make_autopilot(kalman_config());
  const PlaneAngles stern{0.0, 10.0 * kRadPerDeg};
  const dive::model::DivePlaneModel plant{dive::model::PlantParams{}};
  const double q_accel = plant.input_matrix_rad()(1, 1) * stern.stern_rad;  // Q' of the stern, rad/s^2
  for (int k = 0; k <= 50; ++k) {
    with_planes.update({at_depth(20.0), k * kStepS, stern});
    without.update({at_depth(20.0), k * kStepS, PlaneAngles{}});
  }
  // The measurements say rest; the model says the stern pitches the boat: the estimate leans its way.
  EXPECT_GT(kalman_of(with_planes).state()(2) * q_accel, 0.0);
  EXPECT_NEAR(kalman_of(without).state()(2), 0.0, 1e-12);
}

// A gap (longer than max_dt_s) restarts the filter at the measurement.
TEST(DepthAutopilot, GapRestartsTheKalmanFilterAtTheMeasurement) {
  auto ap = make_autopilot(kalman_config());
  for (int k = 0; k <= 100; ++k) ap.update({at_depth(20.0), k * kStepS, PlaneAngles{}});
  EXPECT_EQ(ap.update({at_depth(23.0), 100 * kStepS + 5.0, PlaneAngles{}}).tick.verdict, V::Gap);
  EXPECT_EQ(kalman_of(ap).state()(3), 23.0);
}

namespace {
// Flies the autopilot on the nominal plant from `start` toward target_ft for duration_s, tracking the
// applied planes for the first tracking_s (the backup's planes held at `held`); returns the deepest depth.
double fly_deepest_ft(DepthAutopilot& ap, PlantState s, double target_ft, double duration_s, double tracking_s,
                      PlaneAngles held) {
  const dive::model::DivePlaneModel plant(dive::sim::SimConfig{}.plant);
  ap.set_target(target_ft, 0.0);
  PlaneAngles applied = held;
  double deepest_ft = s.depth_ft;
  for (int k = 0; k * kStepS < duration_s; ++k) {
    const bool tracking = k * kStepS < tracking_s;
    ap.track_applied(tracking);
    const auto out = ap.update({s, k * kStepS, applied});
    applied = tracking ? held : out.command;
    for (int j = 0; j < 4; ++j) s = plant.step_rk4(s, applied, {}, kStepS / 4);
    deepest_ft = std::max(deepest_ft, s.depth_ft);
  }
  return deepest_ft;
}
}  // namespace

// An autopilot that starts against a vehicle descending at 0.25 m/s (0.82 ft/s), 2 m (6.6 ft) short of
// its target, lands on it: its reference starts from the vehicle's depth rate and brakes. Without the
// braking (h_r = h + 2 zeta h' / w, 16 ft ahead of the vehicle) it ran 15.5 ft past.
TEST(DepthAutopilot, ARestartAgainstADescendingVehicleLandsOnTheTarget) {
  auto ap = make_autopilot();
  PlantState s = at_depth(95.6 - 6.6);
  s.heave_ftps = 0.82;
  const double deepest_ft = fly_deepest_ft(ap, s, 95.6, 400.0, 0.0, {});
  EXPECT_LE(deepest_ft - 95.6, 0.33);  // 0.1 m
}

// The same after 5 s of tracking a backup holding level planes: the hand-back ramps to the landing
// reference and the vehicle stops at the target (13.6 ft past without the ramp to it).
TEST(DepthAutopilot, AHandBackMidDescentLandsOnTheTarget) {
  auto ap = make_autopilot();
  PlantState s = at_depth(95.6 - 9.8);
  s.heave_ftps = 0.82;
  const double deepest_ft = fly_deepest_ft(ap, s, 95.6, 400.0, 5.0, {});
  EXPECT_LE(deepest_ft - 95.6, 0.33);
}

namespace {
// Time after the hand-back until the vehicle is within band_ft of target_ft for good, and the peak past it.
std::pair<double, double> handback_settle(double short_ft, double closing_ftps, double band_ft,
                                          double tolerance_ft = dive::sim::SimConfig{}.command.landing_tolerance_ft) {
  dive::sim::SimConfig cfg;
  cfg.command.landing_tolerance_ft = tolerance_ft;
  auto ap = make_autopilot(cfg);
  const double target_ft = 95.6, tracking_s = 5.0;
  PlantState s = at_depth(target_ft - short_ft);
  s.heave_ftps = closing_ftps;
  const dive::model::DivePlaneModel plant(dive::sim::SimConfig{}.plant);
  ap.set_target(target_ft, 0.0);
  PlaneAngles applied{};
  double last_outside_s = 0.0, past_ft = 0.0;
  for (int k = 0; k * kStepS < 300.0; ++k) {
    const bool tracking = k * kStepS < tracking_s;
    ap.track_applied(tracking);
    const auto out = ap.update({s, k * kStepS, applied});
    applied = tracking ? PlaneAngles{} : out.command;
    for (int j = 0; j < 4; ++j) s = plant.step_rk4(s, applied, {}, kStepS / 4);
    if (std::abs(s.depth_ft - target_ft) > band_ft) last_outside_s = k * kStepS;
    past_ft = std::max(past_ft, s.depth_ft - target_ft);
  }
  return {last_outside_s - tracking_s, past_ft};
}
}  // namespace

// Handed back 1.23 m (4.03 ft) short and closing at 0.066 m/s (0.217 ft/s), as in a faults soak after
// SAFE: coasting at that rate covers the 0.63 m to the 0.6 m band in 9.5 s. Braked to never cross, the
// vehicle stopped 1 m short and took 33.4 s; allowed its 3 cm past the target, 14.2 s. Never past by
// more than the tolerance.
TEST(DepthAutopilot, AHandBackCloseToTheTargetDoesNotStopShort) {
  const double tolerance_ft = dive::sim::SimConfig{}.command.landing_tolerance_ft;
  const auto [settle_s, past_ft] = handback_settle(4.03, 0.217, 1.97);
  EXPECT_LE(past_ft, tolerance_ft + 0.01);
  EXPECT_LE(settle_s, 20.0);
  // The same with no tolerance: the stop short this test is about.
  EXPECT_GT(handback_settle(4.03, 0.217, 1.97, 0.0).first, 30.0);
}
