// Exclusive ownership on the command topic: what the backup controller relies on.
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <string>

namespace dive::dds::test {
namespace {

QosProfile command_profile(std::int32_t strength) {
  QosProfile p = reliable(4);
  p.ownership = Ownership::Exclusive;
  p.ownership_strength = strength;
  return p;
}

dive_HydroplaneCommand command(const char* source, std::uint64_t step) {
  dive_HydroplaneCommand c{};
  set_string(c.vehicle_id, "sub-1");
  set_string(c.source_id, source);
  c.stamp_ns = wall_clock_ns();
  c.seq = step;
  c.step = step;
  c.bow_rad = 0.1;
  c.stern_rad = -0.05;
  return c;
}

class ExclusiveOwnership : public ::testing::Test {
 protected:
  // Writes one command from `writer` per round until the reader accepts one from `source`,
  // returning the sources it accepted meanwhile. Bounded: gives up after `timeout`.
  std::set<std::string> write_until_accepted(const Writer<dive_HydroplaneCommand>& writer, const char* source,
                                             Duration timeout) {
    std::set<std::string> seen;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline && seen.count(source) == 0) {
      writer.write(command(source, ++step_));
      reader_.wait_for_data(20ms);
      for (const auto& c : reader_.take()) {
        seen.insert(get_string(c.source_id));
      }
    }
    return seen;
  }

  std::set<std::string> sources_taken() {
    std::set<std::string> seen;
    for (const auto& c : reader_.take()) {
      seen.insert(get_string(c.source_id));
    }
    return seen;
  }

  Participant participant_{test_domain(), kInsecure};
  Topic<dive_HydroplaneCommand> topic_{participant_, topic_name("command"), command_profile(0)};
  QosProfile reader_profile_ = command_profile(0);
  Reader<dive_HydroplaneCommand> reader_{participant_, topic_, reader_profile_};
  std::uint64_t step_ = 0;
};

TEST_F(ExclusiveOwnership, StrongWriterWinsAndWeakTakesOverWhenStrongIsDeleted) {
  std::optional<Writer<dive_HydroplaneCommand>> strong;
  strong.emplace(participant_, topic_, command_profile(20));
  Writer<dive_HydroplaneCommand> weak(participant_, topic_, command_profile(10));
  ASSERT_TRUE(reader_.wait_for_writers(2, kMatchTimeout));

  for (int round = 0; round < 10; ++round) {
    strong->write(command("strong", ++step_));
    weak.write(command("weak", ++step_));
  }
  ASSERT_TRUE(strong->wait_for_acks(kMatchTimeout));
  ASSERT_TRUE(weak.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"strong"});

  strong.reset();  // the autopilot exits: its writer unregisters the instance
  const auto seen = write_until_accepted(weak, "weak", 2s);
  EXPECT_EQ(seen.count("weak"), 1U) << "weak writer's samples must be accepted once the owner is gone";
}

// Cyclone 0.10 renews an instance's reader deadline on every arriving sample, including samples
// it then drops because their writer is weaker (dds_rhc_default.c: the rejected path still runs
// postprocess_instance_update). So a deadline miss releases ownership only if every writer of
// the instance is quiet; a backup that keeps writing never gets in this way.
TEST_F(ExclusiveOwnership, DeadlineReleasesOwnershipOnlyWhenAllWritersAreQuiet) {
  constexpr double kDeadline = 0.5;  // far above any scheduling hiccup between 10 ms writes
  reader_profile_.deadline_s = kDeadline;
  reader_ = Reader<dive_HydroplaneCommand>(participant_, topic_, reader_profile_);
  QosProfile strong_profile = command_profile(20);
  strong_profile.deadline_s = kDeadline;
  QosProfile weak_profile = command_profile(10);
  weak_profile.deadline_s = kDeadline;
  Writer<dive_HydroplaneCommand> strong(participant_, topic_, strong_profile);
  Writer<dive_HydroplaneCommand> weak(participant_, topic_, weak_profile);
  ASSERT_TRUE(reader_.wait_for_writers(2, kMatchTimeout));
  WaitSet ws(participant_);
  reader_.set_status_mask(Status::RequestedDeadlineMissed);
  ws.attach(reader_);

  strong.write(command("strong", ++step_));
  ASSERT_TRUE(strong.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"strong"});

  // The strong writer goes quiet while the weak one keeps writing for twice the deadline:
  // its rejected samples keep the instance's deadline from expiring.
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(2 * kDeadline);
  std::set<std::string> seen;
  while (std::chrono::steady_clock::now() < until) {
    weak.write(command("weak", ++step_));
    ws.wait(10ms);
    for (const auto& s : sources_taken()) {
      seen.insert(s);
    }
  }
  EXPECT_EQ(seen.count("weak"), 0U);
  EXPECT_EQ(reader_.requested_deadline_missed().total_count, 0U);
  EXPECT_GT(reader_.sample_lost().total_count, 0U) << "dropped weaker samples count as lost";

  // Both quiet: the deadline expires, ownership is released and the weak writer gets in.
  ASSERT_TRUE(wait_until(ws, 3s, [&] { return reader_.requested_deadline_missed().total_count > 0; }));
  weak.write(command("weak", ++step_));
  ASSERT_TRUE(weak.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"weak"});

  // When the strong writer resumes, it takes ownership back with its next sample.
  strong.write(command("strong", ++step_));
  ASSERT_TRUE(strong.wait_for_acks(kMatchTimeout));
  weak.write(command("weak", ++step_));
  ASSERT_TRUE(weak.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"strong"});
}

TEST_F(ExclusiveOwnership, WeakTakesOverWhenStrongLosesLiveliness) {
  // Only the strong writer has a lease to lose. The reader requests automatic liveliness with
  // an infinite lease, which both writers satisfy (offered kind >= requested, lease <= requested).
  QosProfile manual = command_profile(20);
  manual.liveliness = Liveliness::ManualByTopic;
  manual.lease_s = 0.2;
  Writer<dive_HydroplaneCommand> strong(participant_, topic_, manual);
  Writer<dive_HydroplaneCommand> weak(participant_, topic_, command_profile(10));
  ASSERT_TRUE(reader_.wait_for_writers(2, kMatchTimeout));

  WaitSet ws(participant_);
  reader_.set_status_mask(Status::LivelinessChanged);
  ws.attach(reader_);

  strong.write(command("strong", ++step_));  // each write asserts the strong writer's liveliness
  ASSERT_TRUE(strong.wait_for_acks(kMatchTimeout));
  weak.write(command("weak", ++step_));
  ASSERT_TRUE(weak.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"strong"});

  // No deadline here: only the lease of the silent strong writer can release ownership, and
  // it does so although the weak writer keeps writing (unlike a deadline, see above).
  LivelinessChanged lc;
  std::set<std::string> seen;
  ASSERT_TRUE(wait_until(ws, 2s, [&] {
    weak.write(command("weak", ++step_));
    seen.merge(sources_taken());
    lc = reader_.liveliness_changed();
    return lc.not_alive_count > 0;
  }));
  EXPECT_EQ(lc.last_publication_handle, strong.instance_handle());
  EXPECT_GT(strong.liveliness_lost().total_count, 0U);

  seen.merge(write_until_accepted(weak, "weak", 2s));
  EXPECT_EQ(seen.count("weak"), 1U);
}

TEST_F(ExclusiveOwnership, UnregisterHandsOwnershipBackAtOnce) {
  Writer<dive_HydroplaneCommand> override_writer(participant_, topic_, command_profile(30));
  Writer<dive_HydroplaneCommand> autopilot(participant_, topic_, command_profile(20));
  ASSERT_TRUE(reader_.wait_for_writers(2, kMatchTimeout));

  override_writer.write(command("safe", ++step_));
  ASSERT_TRUE(override_writer.wait_for_acks(kMatchTimeout));
  autopilot.write(command("l1", ++step_));
  ASSERT_TRUE(autopilot.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"safe"});

  override_writer.unregister_instance(command("safe", 0));  // operator resumed: hand back
  ASSERT_TRUE(override_writer.wait_for_acks(kMatchTimeout));
  autopilot.write(command("l1", ++step_));
  ASSERT_TRUE(autopilot.wait_for_acks(kMatchTimeout));
  EXPECT_EQ(sources_taken(), std::set<std::string>{"l1"});
}

}  // namespace
}  // namespace dive::dds::test
