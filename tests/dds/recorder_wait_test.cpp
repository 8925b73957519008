// node::wait_for_recorder: a service's writers wait for a reader that keeps every sample (dive-record's),
// for no other reader, for a bounded time, and give their status masks back.
#include "node/recorder_wait.hpp"

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace dive::dds::test {
namespace {

QosProfile keep_all() {
  QosProfile p = reliable();
  p.history = History::KeepAll;
  return p;
}

const auto kNeverStop = [] { return false; };
constexpr double kShortBoundS = 0.3;
constexpr double kMatchBoundS = std::chrono::duration<double>(kMatchTimeout).count();

TEST(RecorderWait, AKeepLastReaderIsNotTheRecorder) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), reliable());
  Writer<dive_VehicleState> writer(participant, topic, reliable());
  Reader<dive_VehicleState> controller(participant, topic, reliable(16));
  ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));
  EXPECT_FALSE(node::keep_all_reader_matched(writer));

  const auto r = node::wait_for_recorder("test", participant, {&writer}, kShortBoundS, kNeverStop);
  EXPECT_FALSE(r.matched);
  EXPECT_FALSE(r.stopped);
  EXPECT_GE(r.waited_s, kShortBoundS) << "gave up before its bound";
  ASSERT_EQ(r.unmatched_topics.size(), 1U);
  EXPECT_EQ(r.unmatched_topics[0], topic_name("state"));
}

TEST(RecorderWait, ReturnsOnceEveryWriterHasAKeepAllReaderOfAnotherParticipant) {
  Participant service(test_domain(), kInsecure);
  Participant recorder(test_domain(), kInsecure);
  Topic<dive_HydroplaneCommand> commands(service, topic_name("command"), reliable());
  Topic<dive_AutopilotStatus> statuses(service, topic_name("status"), reliable());
  Writer<dive_HydroplaneCommand> command_writer(service, commands, reliable());
  Writer<dive_AutopilotStatus> status_writer(service, statuses, reliable());
  const auto command_mask = command_writer.status_mask();
  // The recorder's readers, in their own participant: matched only once discovery between the two completes.
  Topic<dive_HydroplaneCommand> r_commands(recorder, topic_name("command"), keep_all());
  Topic<dive_AutopilotStatus> r_statuses(recorder, topic_name("status"), keep_all());
  Reader<dive_HydroplaneCommand> command_recorder(recorder, r_commands, keep_all());
  Reader<dive_AutopilotStatus> status_recorder(recorder, r_statuses, keep_all());

  const auto r = node::wait_for_recorder("test", service, {&command_writer, &status_writer}, kMatchBoundS, kNeverStop);
  EXPECT_TRUE(r.matched);
  EXPECT_TRUE(r.unmatched_topics.empty());
  EXPECT_LT(r.waited_s, kMatchBoundS);
  EXPECT_TRUE(node::keep_all_reader_matched(command_writer));
  EXPECT_TRUE(node::keep_all_reader_matched(status_writer));
  EXPECT_EQ(command_writer.status_mask(), command_mask) << "the writer's status mask is given back";
}

TEST(RecorderWait, NamesOnlyTheWritersLeftWithoutTheRecorder) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_HydroplaneCommand> commands(participant, topic_name("command"), reliable());
  Topic<dive_SupervisorEvent> events(participant, topic_name("event"), reliable());
  Writer<dive_HydroplaneCommand> command_writer(participant, commands, reliable());
  Writer<dive_SupervisorEvent> event_writer(participant, events, reliable());
  Reader<dive_HydroplaneCommand> command_recorder(participant, commands, keep_all());
  ASSERT_TRUE(command_writer.wait_for_readers(1, kMatchTimeout));

  const auto r = node::wait_for_recorder("test", participant, {&command_writer, &event_writer}, kShortBoundS, kNeverStop);
  EXPECT_FALSE(r.matched);
  ASSERT_EQ(r.unmatched_topics.size(), 1U);
  EXPECT_EQ(r.unmatched_topics[0], topic_name("event"));
}

TEST(RecorderWait, StopEndsTheWaitBeforeItsBound) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), reliable());
  Writer<dive_VehicleState> writer(participant, topic, reliable());
  int asked = 0;
  const auto r = node::wait_for_recorder("test", participant, {&writer}, kMatchBoundS, [&] { return ++asked >= 2; });
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.matched);
  EXPECT_EQ(asked, 2);
  EXPECT_LT(r.waited_s, kMatchBoundS);
}

}  // namespace
}  // namespace dive::dds::test
