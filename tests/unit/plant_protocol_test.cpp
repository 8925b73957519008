// The plant's command protocol (node/plant_protocol.hpp): lockstep release, command timeout,
// command-source tracking. Pure classes: time passed in by hand.
#include <gtest/gtest.h>

#include "node/plant_protocol.hpp"

using dive::node::CommandSourceTracker;
using dive::node::CommandTimeout;
using dive::node::LockstepGate;

TEST(LockstepGate, OnlyTheAnswerToThePublishedStepReleases) {
  LockstepGate gate;
  gate.published(7);
  EXPECT_FALSE(gate.answered());
  EXPECT_FALSE(gate.on_command(6));  // a late answer to the previous step
  EXPECT_FALSE(gate.on_command(8));
  EXPECT_TRUE(gate.on_command(7));
  EXPECT_TRUE(gate.on_command(6));   // released stays released until the next publication
  gate.published(8);
  EXPECT_FALSE(gate.answered());
  EXPECT_EQ(gate.awaited_step(), 8u);
}

TEST(LockstepGate, RepublishingTheSameStepKeepsWaitingForIt) {
  LockstepGate gate;
  gate.published(0);
  gate.published(0);
  EXPECT_FALSE(gate.answered());
  EXPECT_TRUE(gate.on_command(0));
}

TEST(CommandTimeout, StartsTimedOutUntilTheFirstCommand) {
  CommandTimeout t(0.5);
  EXPECT_TRUE(t.timed_out());
  EXPECT_FALSE(t.check(100.0));  // already at the safe angles: not a new timeout
  EXPECT_EQ(t.timeouts(), 0u);
  EXPECT_TRUE(t.on_command(100.0));  // the first command "resumes"
  EXPECT_FALSE(t.timed_out());
}

TEST(CommandTimeout, TimesOutOnceAfterTheTimeoutAndResumesOnTheNextCommand) {
  CommandTimeout t(0.5);
  t.on_command(1.0);
  EXPECT_FALSE(t.check(1.5));  // exactly the timeout: not yet (strictly longer)
  EXPECT_FALSE(t.timed_out());
  EXPECT_TRUE(t.check(1.51));
  EXPECT_TRUE(t.timed_out());
  EXPECT_NEAR(t.age_s(1.51), 0.51, 1e-12);
  EXPECT_FALSE(t.check(5.0));  // counted once per timeout
  EXPECT_EQ(t.timeouts(), 1u);
  EXPECT_TRUE(t.on_command(6.0));
  EXPECT_FALSE(t.on_command(6.1));  // not a resumption: commands were flowing
  EXPECT_TRUE(t.check(6.7));
  EXPECT_EQ(t.timeouts(), 2u);
}

TEST(CommandSourceTracker, ReportsEveryChangeOfWhoDrives) {
  CommandSourceTracker s;
  const auto first = s.observe("l1");
  ASSERT_TRUE(first);
  EXPECT_EQ(first->previous, "");
  EXPECT_EQ(first->current, "l1");
  EXPECT_FALSE(s.observe("l1"));
  const auto takeover = s.observe("backup");
  ASSERT_TRUE(takeover);
  EXPECT_EQ(takeover->previous, "l1");
  EXPECT_EQ(takeover->current, "backup");
  EXPECT_TRUE(s.observe("l1"));
  EXPECT_EQ(s.changes(), 3u);
  EXPECT_EQ(s.source(), "l1");
}

// Sequenced lockstep: the step's planes follow the watchdog's verdict, whatever order the answers came in.
namespace {
struct TestPlanes {
  double bow_rad, stern_rad;
};
using Arbiter = dive::node::StepArbiter<TestPlanes>;
using Role = Arbiter::Role;
}  // namespace

TEST(StepArbiter, ADeferringWatchdogWaitsForTheAutopilotsAnswerInEitherOrder) {
  for (const bool autopilot_first : {true, false}) {
    Arbiter a;
    a.published(5);
    if (autopilot_first) {
      EXPECT_TRUE(a.offer(Role::Autopilot, 5, {0.1, -0.2}, "l1"));
      EXPECT_EQ(a.decided(), nullptr) << "no verdict yet";
      EXPECT_TRUE(a.offer(Role::Standby, 5, {0.3, 0.3}, "backup"));
    } else {
      EXPECT_TRUE(a.offer(Role::Standby, 5, {0.3, 0.3}, "backup"));
      EXPECT_EQ(a.decided(), nullptr) << "the watchdog defers, the autopilot has not answered";
      EXPECT_TRUE(a.offer(Role::Autopilot, 5, {0.1, -0.2}, "l1"));
    }
    ASSERT_NE(a.decided(), nullptr);
    EXPECT_EQ(a.decided()->source, "l1");
    EXPECT_DOUBLE_EQ(a.decided()->planes.bow_rad, 0.1);
  }
}

TEST(StepArbiter, TheOverrideDecidesEvenWhenTheAutopilotAnsweredFirst) {
  Arbiter a;
  a.published(9);
  a.offer(Role::Autopilot, 9, {0.1, 0.1}, "l1");
  a.offer(Role::Override, 9, {-0.05, 0.02}, "backup");
  ASSERT_NE(a.decided(), nullptr);
  EXPECT_EQ(a.decided()->source, "backup");
  // The override alone decides (a dead autopilot never answers).
  Arbiter b;
  b.published(9);
  b.offer(Role::Override, 9, {0.0, 0.0}, "safe");
  ASSERT_NE(b.decided(), nullptr);
  EXPECT_EQ(b.decided()->source, "safe");
}

TEST(StepArbiter, AnswersToOtherStepsDoNotCountAndANewStepForgetsTheOld) {
  Arbiter a;
  a.published(3);
  EXPECT_FALSE(a.offer(Role::Override, 2, {0.2, 0.2}, "backup"));  // late answer to the previous state
  EXPECT_FALSE(a.offer(Role::Standby, 4, {0.2, 0.2}, "backup"));
  EXPECT_EQ(a.decided(), nullptr);
  a.offer(Role::Override, 3, {0.2, 0.2}, "backup");
  a.published(4);
  EXPECT_EQ(a.decided(), nullptr) << "the override of step 3 does not carry over";
  EXPECT_EQ(a.step(), 4u);
}

TEST(StepArbiter, ALaterAnswerOfTheSameRoleReplacesTheEarlier) {
  Arbiter a;
  a.published(7);
  a.offer(Role::Override, 7, {0.0, 0.0}, "safe");
  a.offer(Role::Override, 7, {0.1, -0.1}, "backup");  // SAFE, then BACKUP while the step is held
  ASSERT_NE(a.decided(), nullptr);
  EXPECT_EQ(a.decided()->source, "backup");
  EXPECT_DOUBLE_EQ(a.decided()->planes.stern_rad, -0.1);
}

TEST(StepArbiter, WithoutAWatchdogTheAutopilotsAnswerDecides) {
  Arbiter a;
  a.published(4);
  a.offer(Role::Autopilot, 4, {0.1, 0.1}, "l1");
  EXPECT_EQ(a.decided(), nullptr) << "a watchdog is there: its verdict is awaited";
  a.set_watchdog_present(false);
  ASSERT_NE(a.decided(), nullptr);
  EXPECT_EQ(a.decided()->source, "l1");
  a.offer(Role::Override, 4, {0.0, 0.0}, "backup");  // a restarted watchdog answers the held step
  EXPECT_EQ(a.decided()->source, "backup");
}

// The command writers' lease in config/qos.yaml (command.lease_s): how long a silent writer keeps its rank.
constexpr double kLeaseS = 0.5;
constexpr double kStepS = 0.02;  // 50 Hz

TEST(CommandRanking, TheAutopilotOutranksTheStandbyWhileItsCommandsKeepComing) {
  dive::node::CommandRanking r(kLeaseS);
  EXPECT_TRUE(r.offer(Role::Standby, 0.0));  // no autopilot yet: the backup drives
  EXPECT_TRUE(r.offer(Role::Autopilot, 1.0));
  EXPECT_FALSE(r.offer(Role::Standby, 1.0 + kStepS));
  EXPECT_FALSE(r.offer(Role::Standby, 1.0 + kLeaseS - kStepS));
  // Killed at 1.0 s: one lease later the standby drives, as the exclusive ownership handed over.
  EXPECT_TRUE(r.offer(Role::Standby, 1.0 + kLeaseS + kStepS));
}

TEST(CommandRanking, TheOverrideOutranksTheAutopilotUntilTheStandbyIsBack) {
  dive::node::CommandRanking r(kLeaseS);
  EXPECT_TRUE(r.offer(Role::Autopilot, 0.0));
  EXPECT_TRUE(r.offer(Role::Override, kStepS));        // the watchdog takes the planes over a live autopilot
  for (double t = 2 * kStepS; t < 10.0; t += kStepS) {
    EXPECT_FALSE(r.offer(Role::Autopilot, t));  // and keeps them while the live autopilot writes on
    EXPECT_TRUE(r.offer(Role::Override, t));
  }
  // Hand-back: the watchdog releases its override, its standby writes again; the autopilot drives.
  EXPECT_FALSE(r.offer(Role::Standby, 10.0 + kStepS));
  EXPECT_TRUE(r.offer(Role::Autopilot, 10.0 + 2 * kStepS));
}

TEST(CommandRanking, AnOverrideThatFellSilentNoLongerOutranks) {
  dive::node::CommandRanking r(kLeaseS);
  EXPECT_TRUE(r.offer(Role::Override, 0.0));
  EXPECT_FALSE(r.offer(Role::Autopilot, kLeaseS - kStepS));  // a killed watchdog's override, within its lease
  EXPECT_TRUE(r.offer(Role::Autopilot, kLeaseS + kStepS));
}
