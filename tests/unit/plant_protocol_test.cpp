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
