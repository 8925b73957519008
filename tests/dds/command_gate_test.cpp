// The plant's command-writer gate (common/node/wire.hpp): only writers offering one of the
// configured command strengths are obeyed; the strength comes from the matched publication's QoS.
#include "dds/dive_topics.hpp"
#include "dds/qos_config.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "node/wire.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>

namespace dive::dds::test {
namespace {

constexpr std::int32_t kBoughtStrength = 1000;  // issue 10: a foreign script's strength

dive_HydroplaneCommand command(const char* source, std::uint64_t step) {
  dive_HydroplaneCommand c{};
  set_string(c.vehicle_id, "sub-1");
  set_string(c.source_id, source);
  c.seq = c.step = step;
  c.bow_rad = 0.1;
  return c;
}

class CommandGate : public ::testing::Test {
 protected:
  QosProfile profile(const char* name) const { return find_profile(qos_, name); }
  QosProfile foreign_profile() const {
    QosProfile p = profile("command");
    p.ownership_strength = kBoughtStrength;
    return p;
  }
  // Writes from `writer` until the reader holds a sample, then returns the gate's verdicts by source.
  // Bounded by kMatchTimeout.
  std::set<std::string> obeyed_sources(std::set<std::string>* refused = nullptr) {
    std::set<std::string> obeyed;
    for (const auto& s : reader_.take_samples()) {
      if (!s.info.valid_data) continue;
      const auto v = gate_.judge(s.info.publication_handle);
      (v.allowed ? obeyed : *(refused ? refused : &obeyed)).insert(get_string(s.data.source_id));
    }
    return obeyed;
  }

  // The gate's listener takes the reader's subscription-matched status, so a waitset on it would not
  // wake (ReaderBase::wait_for_writers): the match count is polled, bounded by kMatchTimeout.
  bool writers_matched(std::uint32_t count) const {
    const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
    while (reader_.subscription_matched().current_count != count && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    return reader_.subscription_matched().current_count == count;
  }

  QosProfiles qos_ = load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
  Participant participant_{test_domain(), kInsecure};
  Topic<dive_HydroplaneCommand> topic_{participant_, topic_name("command"), profile("command")};
  // Both partitions (the autopilot's and the watchdog's): the gate judges strengths whoever wrote them.
  Reader<dive_HydroplaneCommand> reader_{participant_, topic_, profile("command_observer")};
  dive::node::CommandWriterGate gate_{reader_.handle(), dive::node::command_writer_strengths(qos_)};
  std::uint64_t step_ = 0;
};

TEST_F(CommandGate, StrengthsComeFromTheCommandProfiles) {
  EXPECT_EQ(dive::node::command_writer_strengths(qos_), (std::set<std::int32_t>{10, 20, 30}));
}

TEST_F(CommandGate, BoughtStrengthIsRefusedAndConfiguredOnesObeyed) {
  Writer<dive_HydroplaneCommand> backup(participant_, topic_, profile("command_backup"));
  ASSERT_TRUE(writers_matched(1));
  backup.write(command("backup", ++step_));
  ASSERT_TRUE(reader_.wait_for_data(kMatchTimeout));
  EXPECT_EQ(obeyed_sources(), std::set<std::string>{"backup"});

  std::optional<Writer<dive_HydroplaneCommand>> foreign;
  foreign.emplace(participant_, topic_, foreign_profile());
  ASSERT_TRUE(writers_matched(2));
  foreign->write(command("l1", ++step_));  // it claims to be the autopilot
  ASSERT_TRUE(reader_.wait_for_data(kMatchTimeout));
  std::set<std::string> refused;
  EXPECT_TRUE(obeyed_sources(&refused).empty());
  EXPECT_EQ(refused, std::set<std::string>{"l1"});
  EXPECT_EQ(gate_.refused_writers(), 1U);
  const auto verdict = gate_.judge(foreign->instance_handle());
  EXPECT_FALSE(verdict.allowed);
  EXPECT_FALSE(verdict.first_sample) << "cached per publication handle";
  ASSERT_TRUE(verdict.strength.has_value());
  EXPECT_EQ(*verdict.strength, kBoughtStrength);

  // Pinned limitation, measured: with exclusive ownership Cyclone delivers only the strongest
  // writer's samples, so while the 1000-strength writer writes, the backup's samples never reach
  // the reader: the plant follows nobody (and, realtime, goes to the safe angles after
  // command_timeout_s). Permissions are what keep such a writer out (docs/security.md).
  for (int i = 0; i < 5; ++i) {
    backup.write(command("backup", ++step_));
    foreign->write(command("l1", ++step_));
  }
  ASSERT_TRUE(backup.wait_for_acks(kMatchTimeout));
  ASSERT_TRUE(foreign->wait_for_acks(kMatchTimeout));
  refused.clear();
  EXPECT_TRUE(obeyed_sources(&refused).empty());
  EXPECT_EQ(refused, std::set<std::string>{"l1"});

  // Once the foreign writer is gone, the backup controls again with its next sample.
  foreign.reset();
  const auto deadline = std::chrono::steady_clock::now() + kMatchTimeout;
  std::set<std::string> obeyed;
  while (obeyed.empty() && std::chrono::steady_clock::now() < deadline) {
    backup.write(command("backup", ++step_));
    reader_.wait_for_data(20ms);
    obeyed = obeyed_sources();
  }
  EXPECT_EQ(obeyed, std::set<std::string>{"backup"});
}

// A writer that writes and is gone before the plant's next step takes its samples (divectl's raw
// publisher, any tool that writes and exits; CI saw the plant refuse 3 commands "from 0 foreign
// writers" this way): its strength was read when it matched, so it is judged like any other.
TEST_F(CommandGate, AWriterGoneBeforeItsSamplesAreTakenIsJudgedByItsStrength) {
  auto write_and_leave = [&](const QosProfile& p, const char* source) {
    Writer<dive_HydroplaneCommand> writer(participant_, topic_, p);
    ASSERT_TRUE(writers_matched(1));
    writer.write(command(source, ++step_));
    ASSERT_TRUE(writer.wait_for_acks(kMatchTimeout));
  };
  write_and_leave(profile("command_backup"), "backup");
  ASSERT_TRUE(writers_matched(0));
  EXPECT_EQ(obeyed_sources(), std::set<std::string>{"backup"});
  EXPECT_EQ(gate_.refused_writers(), 0U);

  write_and_leave(foreign_profile(), "l1");
  ASSERT_TRUE(writers_matched(0));
  std::set<std::string> refused;
  EXPECT_TRUE(obeyed_sources(&refused).empty());
  EXPECT_EQ(refused, std::set<std::string>{"l1"});
  EXPECT_EQ(gate_.refused_writers(), 1U);
}

}  // namespace
}  // namespace dive::dds::test
