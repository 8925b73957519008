// Supervisor with time moved by hand (PX4 failsafe-test style): every detector, every transition,
// hysteresis and recovery.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "supervision/detectors.hpp"
#include "supervision/supervisor.hpp"

using namespace dive::supervision;

namespace {
SupervisorParams params() {
  SupervisorParams p;
  p.recovery_s = 10.0;
  p.clear_hold_s = 1.0;
  p.start_in_backup = false;  // most cases start from NOMINAL; the start-up case below does not
  return p;
}

SupervisorInputs healthy() { return SupervisorInputs{}; }

// The autopilot's liveliness lost (a dead process), the rest healthy.
SupervisorInputs autopilot_dead() {
  SupervisorInputs in = healthy();
  in.autopilot_alive = false;
  return in;
}

// The operator's resume request (divectl resume) on otherwise healthy inputs.
SupervisorInputs operator_resume() {
  SupervisorInputs in = healthy();
  in.operator_resume = true;
  return in;
}

// Runs the supervisor at 50 Hz from t0 to t1 with the given inputs; returns the last decision.
SupervisorDecision run(Supervisor& s, double& t, double until, const SupervisorInputs& in) {
  SupervisorDecision d;
  for (; t < until; t += 0.02) d = s.update(t, in);
  return d;
}

struct FaultCase {
  const char* name;
  std::function<void(SupervisorInputs&)> inject;
  Reason expected;
  double max_detection_s;  // from injection to BACKUP
};
}  // namespace

TEST(HoldDetector, TripsAfterHoldClearsAfterClearHold) {
  HoldDetector d(1.0, 0.5);
  EXPECT_FALSE(d.update(0.0, true));
  EXPECT_FALSE(d.update(0.9, true));
  EXPECT_TRUE(d.update(1.0, true));
  EXPECT_TRUE(d.update(1.2, false));  // clear hold not yet elapsed
  EXPECT_TRUE(d.update(1.6, false));
  EXPECT_FALSE(d.update(1.7, false));
  EXPECT_FALSE(d.update(1.8, true));  // the trip hold restarts
}

TEST(ThresholdDetector, HysteresisInValue) {
  ThresholdDetector d(1.5, 1.0, 0.0, 0.0);
  EXPECT_FALSE(d.update(0.0, 1.4));
  EXPECT_TRUE(d.update(0.1, 1.6));
  EXPECT_TRUE(d.update(0.2, 1.2));   // between clear and trip: stays tripped
  EXPECT_FALSE(d.update(0.3, 0.9));
  EXPECT_FALSE(d.update(0.4, 1.2));  // between clear and trip: stays clear
  EXPECT_TRUE(d.update(0.5, std::nan("")));  // non-finite counts as over
}

TEST(Supervisor, StaysNominalWhenEverythingIsHealthy) {
  Supervisor s(params());
  double t = 0.0;
  const auto d = run(s, t, 100.0, healthy());
  EXPECT_EQ(d.mode, Mode::Nominal);
  EXPECT_EQ(d.reason, Reason::None);
}

class SupervisorFault : public testing::TestWithParam<FaultCase> {};

TEST_P(SupervisorFault, GoesToBackupInTimeAndRecovers) {
  const FaultCase& c = GetParam();
  Supervisor s(params());
  double t = 0.0;
  run(s, t, 5.0, healthy());
  SupervisorInputs bad = healthy();
  c.inject(bad);
  const double injected = t;
  double detected = -1.0;
  int transitions = 0;
  for (; t < injected + c.max_detection_s + 0.05; t += 0.02) {
    const auto d = s.update(t, bad);
    transitions += d.changed;
    if (d.mode == Mode::Backup && detected < 0.0) {
      detected = t;
      EXPECT_EQ(d.reason, c.expected) << d.detail;
      EXPECT_FALSE(d.detail.empty());
    }
  }
  ASSERT_GE(detected, 0.0) << c.name << " not detected within " << c.max_detection_s << " s";
  EXPECT_LE(detected - injected, c.max_detection_s + 1e-9);
  EXPECT_EQ(transitions, 1) << "every transition is reported once";
  // Healthy again: not before recovery_s (+ the detectors' clear hold), then NOMINAL with RECOVERED.
  const double healed = t;
  auto d = run(s, t, healed + 10.0, healthy());
  EXPECT_EQ(d.mode, Mode::Backup);
  d = run(s, t, healed + 12.5, healthy());
  EXPECT_EQ(d.mode, Mode::Nominal);
  EXPECT_EQ(d.reason, Reason::Recovered);
}

INSTANTIATE_TEST_SUITE_P(
    EveryDetector, SupervisorFault,
    testing::Values(
        FaultCase{"status deadline", [](SupervisorInputs& i) { i.status_age_s = 0.3; }, Reason::CommandDeadline, 0.02},
        FaultCase{"liveliness", [](SupervisorInputs& i) { i.autopilot_alive = false; }, Reason::LivelinessLost, 0.02},
        FaultCase{"non-finite", [](SupervisorInputs& i) { i.autopilot_finite = false; }, Reason::NonFinite, 0.02},
        FaultCase{"tracking", [](SupervisorInputs& i) { i.model_tracking_error_m = 3.5; }, Reason::TrackingError, 2.02},
        FaultCase{"prediction", [](SupervisorInputs& i) { i.prediction_error_norm = 0.1; }, Reason::PredictionError, 2.02},
        // Saturation and pinned estimates are faults only with a loss of progress: 2.5 m from the
        // target (above the 2 m progress floor) and not closing on it.
        FaultCase{"saturation", [](SupervisorInputs& i) { i.bow_saturated = true; i.depth_m = 2.5; },
                  Reason::Saturation, 10.02},
        FaultCase{"pinned", [](SupervisorInputs& i) { i.at_projection_bound = 4; i.depth_m = 2.5; i.target_depth_m = 5.0; },
                  Reason::EstimatePinned, 10.02},
        FaultCase{"pitch limit", [](SupervisorInputs& i) { i.pitch_rad = 0.4; }, Reason::OperatingLimit, 0.52},
        FaultCase{"depth limit", [](SupervisorInputs& i) { i.depth_m = 301.0; }, Reason::OperatingLimit, 0.52},
        FaultCase{"rate limit", [](SupervisorInputs& i) { i.depth_rate_mps = -2.5; }, Reason::OperatingLimit, 0.52}),
    [](const testing::TestParamInfo<FaultCase>& info) {
      std::string n = info.param.name;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(Supervisor, BriefGlitchesBelowHoldTimesDoNotTrip) {
  Supervisor s(params());
  double t = 0.0;
  SupervisorInputs glitch = healthy();
  glitch.model_tracking_error_m = 3.5;  // 1 s over the envelope, hold is 2 s
  glitch.bow_saturated = true;          // 1 s saturated, hold is 10 s
  run(s, t, 1.0, healthy());
  auto d = run(s, t, 2.0, glitch);
  EXPECT_EQ(d.mode, Mode::Nominal);
  d = run(s, t, 30.0, healthy());
  EXPECT_EQ(d.mode, Mode::Nominal);
}

TEST(Supervisor, SignalHoveringBetweenClearAndTripDoesNotFlap) {
  Supervisor s(params());
  double t = 0.0;
  SupervisorInputs in = healthy();
  in.prediction_error_norm = 0.1;
  run(s, t, 3.0, in);
  ASSERT_EQ(s.mode(), Mode::Backup);
  int changes = 0;
  for (double v : {0.06, 0.079, 0.081, 0.05, 0.07}) {  // all above the 0.04 clear level
    in.prediction_error_norm = v;
    for (double until = t + 5.0; t < until; t += 0.02) changes += s.update(t, in).changed;
  }
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(s.mode(), Mode::Backup);
}

TEST(Supervisor, RecoveryWaitsForABumplessHandBack) {
  Supervisor s(params());
  double t = 0.0;
  run(s, t, 1.0, autopilot_dead());
  SupervisorInputs jumpy = healthy();
  jumpy.command_gap_rad = 0.1;  // 5.7 deg > 2 deg
  auto d = run(s, t, 30.0, jumpy);
  EXPECT_EQ(d.mode, Mode::Backup);
  // The gap is low-passed (tau 1 s): from 0.1 rad it falls below 0.035 rad after ln(0.1/0.035) = 1.05 s.
  d = run(s, t, 30.9, healthy());
  EXPECT_EQ(d.mode, Mode::Backup);
  d = run(s, t, 31.2, healthy());
  EXPECT_EQ(d.mode, Mode::Nominal);
}

TEST(Supervisor, OneQuietSampleAmongPlaneWorkIsNoHandBack) {
  // The law 5.7 deg off the applied planes except every tenth step: the old instantaneous gate handed
  // back at the first quiet sample (a 5.7 deg bump one step later); the filtered gap stays at ~5 deg.
  Supervisor s(params());
  double t = 0.0;
  run(s, t, 1.0, autopilot_dead());
  SupervisorInputs in = healthy();
  for (int k = 0; t < 120.0; ++k, t += 0.02) {
    in.command_gap_rad = k % 10 == 0 ? 0.0 : 0.1;
    s.update(t, in);
  }
  EXPECT_EQ(s.mode(), Mode::Backup);
  EXPECT_GT(s.signals().command_gap_filtered_rad, 0.08);
}

TEST(Supervisor, GapNoiseBelowTheStepHandsBackPromptly) {
  // Planes working hard under the backup, the law following them within 1 deg each step: hand back
  // after recovery_s (+ clear hold), not minutes later.
  Supervisor s(params());
  double t = 0.0;
  run(s, t, 1.0, autopilot_dead());
  SupervisorInputs in = healthy();
  double back_at = -1.0;
  for (int k = 0; t < 60.0 && back_at < 0.0; ++k, t += 0.02) {
    in.command_gap_rad = k % 2 == 0 ? 0.0 : 0.0175;
    if (s.update(t, in).mode == Mode::Nominal) back_at = t;
  }
  ASSERT_GT(back_at, 0.0);
  EXPECT_LT(back_at, 1.0 + 1.0 + 10.0 + 0.1);  // fault end + clear hold + recovery_s
}

TEST(ProgressMonitor, NoVerdictUntilTheWindowIsFull) {
  ProgressMonitor m(2.0, 10.0);
  for (double t = 0.0; t < 9.9; t += 0.02) EXPECT_FALSE(m.update(t, 5.0)) << t;
  EXPECT_TRUE(m.update(10.0, 5.0));  // 5 m off, as far as 10 s ago: no progress
}

TEST(ProgressMonitor, ClosingOnTheModelIsProgress) {
  // Table 2-like: the vehicle lags the model by up to 2.6 m (above the floor) and closes at 5 cm/s.
  ProgressMonitor m(2.0, 10.0);
  bool lost = false;
  for (double t = 0.0; t < 60.0; t += 0.02) lost |= m.update(t, 2.6 - 0.05 * t);
  EXPECT_FALSE(lost);
}

TEST(ProgressMonitor, GrowingOrStuckErrorAboveTheFloorIsNoProgress) {
  ProgressMonitor growing(2.0, 10.0), stuck(2.0, 10.0), small(2.0, 10.0);
  bool g = false, st = false, sm = false;
  for (double t = 0.0; t <= 20.0; t += 0.02) {
    g = growing.update(t, -(2.0 + 0.02 * t));  // sign does not matter: |h - h_model|
    st = stuck.update(t, 2.5);
    sm = small.update(t, 1.5 + 0.02 * t);  // growing, but at most 1.9 m: below the floor
  }
  EXPECT_TRUE(g);
  EXPECT_TRUE(st);
  EXPECT_FALSE(sm);
  EXPECT_NEAR(growing.error_then_m(), 2.2, 0.05);  // |e| 10 s before t = 20
  ProgressMonitor nan(2.0, 10.0);
  EXPECT_TRUE(nan.update(0.0, std::nan("")));
}

TEST(Supervisor, HardManoeuvreInCalmWaterIsNotAFault) {
  // Measured in calm water (tests/failover/calm_matrix_test.py, docs/soak.md): a 90 ft step keeps the
  // bow at 30 deg for ~200 s with the vehicle at most 0.91 m behind the reference model and sigma at
  // its bound throughout. Inject worse: 1.5 m lag growing, bow saturated, mu and sigma pinned, 300 s.
  // The vehicle closes on the 27.4 m (90 ft) target at the reference rate limit, 0.25 m/s.
  Supervisor s(params());
  double t = 0.0;
  SupervisorInputs in = healthy();
  in.bow_saturated = true;
  in.at_projection_bound = 4 | 16;
  in.target_depth_m = 27.432;
  int changes = 0;
  for (; t < 300.0; t += 0.02) {
    in.model_tracking_error_m = -1.5 * std::min(1.0, t / 100.0);
    in.depth_m = std::min(in.target_depth_m, 0.25 * t);
    changes += s.update(t, in).changed;
  }
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(s.mode(), Mode::Nominal);
}

TEST(Supervisor, FallingBehindTheModelWhileClosingOnTheTargetIsNotAFault) {
  // The paper's controlled 5x sea (Table 5), a 9.1 m ascent from 29.1 m as recorded in a sea-5x soak: the
  // bow at 30 deg from the start, the vehicle rising at 0.06-0.09 m/s while the reference model climbs
  // at 0.25 m/s, so the lag behind the model grew from 1.3 m to 2.0 m in 10 s. Closing on the target is
  // progress, however far behind the model (which the 3 m tracking envelope bounds on its own).
  Supervisor s(params());
  double t = 0.0;
  SupervisorInputs in = healthy();
  in.depth_m = 29.144;
  in.target_depth_m = 29.144;
  run(s, t, 20.0, in);
  in.target_depth_m = 20.0;
  in.bow_saturated = true;
  const double t0 = t;
  int changes = 0;
  for (; t < t0 + 60.0; t += 0.02) {
    const double since_s = t - t0;
    in.depth_m = 29.144 - 0.06 * since_s;
    in.model_tracking_error_m = std::min(2.9, 1.3 + 0.07 * since_s);  // behind, inside the envelope
    changes += s.update(t, in).changed;
  }
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(s.mode(), Mode::Nominal) << s.decision().detail;
  EXPECT_FALSE(s.signals().no_progress);
}

TEST(Supervisor, SaturatedWithTheErrorGrowingTrips) {
  // Loss of control: bow pinned, the vehicle 2 m short of its target and drifting away from it at 5 cm/s
  // (a 10x-sea dive leaves the model by 1.8-9.2 m). It trips on saturation before the 3 m envelope would.
  Supervisor s(params());
  double t = 0.0;
  SupervisorInputs in = healthy();
  in.target_depth_m = 20.0;
  in.depth_m = 18.0;
  run(s, t, 20.0, in);
  in.bow_saturated = true;
  const double t0 = t;
  SupervisorDecision d;
  for (; t < t0 + 19.0 && s.mode() == Mode::Nominal; t += 0.02) {
    in.depth_m = 18.0 - 0.05 * (t - t0);
    in.model_tracking_error_m = 2.0 + 0.05 * (t - t0);
    d = s.update(t, in);
  }
  EXPECT_EQ(d.mode, Mode::Backup);
  EXPECT_EQ(d.reason, Reason::Saturation) << d.detail;
  EXPECT_NEAR(t - t0, 10.0, 0.1);  // the saturation hold; the error is 2.5 m, still inside the envelope
}

TEST(Supervisor, SurfaceTargetIsInsideTheOperatingLimits) {
  // A surfacing manoeuvre ends at -0.00 m: the depth limit sits 1 m above the surface.
  Supervisor s(params());
  double t = 0.0;
  SupervisorInputs in = healthy();
  in.depth_m = -0.004;
  EXPECT_EQ(run(s, t, 60.0, in).mode, Mode::Nominal);
  in.depth_m = -1.2;  // broaching: still a limit
  EXPECT_EQ(run(s, t, 61.0, in).reason, Reason::OperatingLimit);
}

TEST(Supervisor, OperatorAckRequiredWhenConfigured) {
  auto p = params();
  p.require_operator_ack = true;
  Supervisor s(p);
  double t = 0.0;
  run(s, t, 1.0, autopilot_dead());
  auto d = run(s, t, 60.0, healthy());
  EXPECT_EQ(d.mode, Mode::Backup);
  d = s.update(t, operator_resume());
  EXPECT_EQ(d.mode, Mode::Nominal);
  EXPECT_EQ(d.reason, Reason::OperatorResume);
}

TEST(Supervisor, RepeatedFaultsLatchBackupUntilResume) {
  Supervisor s(params());  // max_auto_recoveries = 2
  double t = 0.0;
  SupervisorInputs diverging = healthy();
  diverging.prediction_error_norm = 0.2;
  for (int k = 0; k < 2; ++k) {
    run(s, t, t + 3.0, diverging);
    ASSERT_EQ(s.mode(), Mode::Backup);
    run(s, t, t + 12.0, healthy());
    ASSERT_EQ(s.mode(), Mode::Nominal) << "auto recovery " << k;
  }
  run(s, t, t + 3.0, diverging);
  auto d = run(s, t, t + 60.0, healthy());
  EXPECT_EQ(d.mode, Mode::Backup) << "third fault: latched";
  EXPECT_EQ(s.update(t, operator_resume()).mode, Mode::Nominal);
}

TEST(Supervisor, LostStateGoesSafeAndTheBackupDrivesOnceStatesReturn) {
  // No vehicle state (a paused or restarting plant) is not a controller fault: SAFE holds the planes
  // while it lasts, the backup drives once valid states are back (after the clear hold), and the
  // autopilot gets the planes through the normal recovery path, with no operator.
  auto p = params();
  Supervisor s(p);
  double t = 0.0;
  run(s, t, 1.0, healthy());
  SupervisorInputs lost = healthy();
  lost.state_age_s = p.state_timeout_s + 0.5;
  auto d = s.update(t, lost);
  EXPECT_EQ(d.mode, Mode::Safe);
  EXPECT_EQ(d.reason, Reason::StateDeadline);
  d = run(s, t, t + 10.0, lost);
  EXPECT_EQ(d.mode, Mode::Safe) << "SAFE lasts as long as the states are missing";
  d = run(s, t, t + 0.5 * p.clear_hold_s, healthy());
  EXPECT_EQ(d.mode, Mode::Safe) << "the state must be back for the clear hold first";
  d = run(s, t, t + p.clear_hold_s, healthy());
  EXPECT_EQ(d.mode, Mode::Backup);
  d = run(s, t, t + p.recovery_s + 2.0 * p.clear_hold_s, healthy());
  EXPECT_EQ(d.mode, Mode::Nominal);
}

TEST(Supervisor, SafeForAnExceededLimitOnlyAnOperatorLeaves) {
  auto p = params();
  p.backup_grace_s = 5.0;
  Supervisor s(p);
  double t = 0.0;
  SupervisorInputs deep = healthy();
  deep.depth_m = p.max_depth_m + 50.0;
  auto d = run(s, t, p.backup_grace_s + 2.0, deep);
  ASSERT_EQ(d.mode, Mode::Safe);
  d = run(s, t, t + 60.0, healthy());
  EXPECT_EQ(d.mode, Mode::Safe);
  EXPECT_EQ(s.update(t, operator_resume()).mode, Mode::Backup);
}

TEST(Supervisor, TimeResetRestartsInBackupWithoutCountingAFault) {
  auto p = params();
  Supervisor s(p);
  double t = 0.0;
  auto d = run(s, t, p.recovery_s + 2.0 * p.clear_hold_s, healthy());
  ASSERT_EQ(d.mode, Mode::Nominal);
  // More resets than max_auto_recoveries within the window: none is a fault, so none latches.
  for (int k = 0; k <= p.max_auto_recoveries + 1; ++k) {
    d = s.restart(t, "plant restarted");
    EXPECT_TRUE(d.changed);
    EXPECT_EQ(d.mode, Mode::Backup);
    EXPECT_EQ(d.reason, Reason::TimeReset);
    d = run(s, t, t + p.recovery_s + 2.0 * p.clear_hold_s, healthy());
    EXPECT_EQ(d.mode, Mode::Nominal) << "reset " << k;
  }
}

TEST(Supervisor, LimitsPersistingUnderBackupGoSafe) {
  auto p = params();
  p.backup_grace_s = 5.0;
  Supervisor s(p);
  double t = 0.0;
  SupervisorInputs deep = healthy();
  deep.depth_m = 350.0;
  auto d = run(s, t, 1.0, deep);
  EXPECT_EQ(d.mode, Mode::Backup);
  d = run(s, t, 7.0, deep);
  EXPECT_EQ(d.mode, Mode::Safe);
  EXPECT_EQ(d.reason, Reason::OperatingLimit);
}

TEST(SupervisorParams, ValidateNamesTheProblem) {
  SupervisorParams p;
  EXPECT_TRUE(p.validate().empty());
  p.tracking_clear_m = 3.0;  // not below the 3.0 m envelope
  EXPECT_NE(p.validate().find("tracking_clear_m"), std::string::npos);
}

TEST(Supervisor, StartsInBackupAndHandsOverOnlyAfterTheRecoveryTime) {
  Supervisor s(SupervisorParams{});  // start_in_backup defaults to true
  EXPECT_EQ(s.mode(), Mode::Backup);
  double t = 0.0;
  auto d = run(s, t, 9.9, healthy());
  EXPECT_EQ(d.mode, Mode::Backup);
  d = run(s, t, 10.1, healthy());
  EXPECT_EQ(d.mode, Mode::Nominal);
  EXPECT_EQ(d.reason, Reason::Recovered);
}
