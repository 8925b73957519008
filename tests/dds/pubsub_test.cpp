// Writer -> reader behaviour of the RAII layer: round trip, durability, deadline, statuses.
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <optional>

namespace dive::dds::test {
namespace {

dive_VehicleState make_state(std::uint64_t step) {
  dive_VehicleState s{};
  set_string(s.vehicle_id, "sub-1");
  s.stamp_ns = wall_clock_ns();
  s.seq = step + 1;
  s.step = step;
  s.sim_time_s = 0.1 * static_cast<double>(step);
  s.depth_m = 12.5;
  s.pitch_rad = -0.0123;
  s.heave_velocity_mps = 0.31;
  s.depth_rate_mps = -0.27;
  s.pitch_rate_radps = 0.004;
  s.bow_applied_rad = 0.5235987755982988;
  s.stern_applied_rad = -0.1;
  return s;
}

TEST(PubSub, VehicleStateRoundTripKeepsEveryField) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), reliable());
  Reader<dive_VehicleState> reader(participant, topic, reliable());
  Writer<dive_VehicleState> writer(participant, topic, reliable());
  ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));

  const dive_VehicleState sent = make_state(41);
  writer.write(sent);
  ASSERT_TRUE(reader.wait_for_data(kMatchTimeout));
  const auto samples = reader.take_samples();
  ASSERT_EQ(samples.size(), 1U);
  const auto& [got, info] = samples[0];
  EXPECT_TRUE(info.valid_data);
  EXPECT_EQ(info.instance_state, InstanceState::Alive);
  EXPECT_EQ(info.publication_handle, writer.instance_handle());
  EXPECT_GT(info.source_timestamp_ns, 0);

  EXPECT_EQ(get_string(got.vehicle_id), "sub-1");
  EXPECT_EQ(got.stamp_ns, sent.stamp_ns);
  EXPECT_EQ(got.seq, 42U);
  EXPECT_EQ(got.step, 41U);
  EXPECT_DOUBLE_EQ(got.sim_time_s, sent.sim_time_s);
  EXPECT_DOUBLE_EQ(got.depth_m, 12.5);
  EXPECT_DOUBLE_EQ(got.pitch_rad, -0.0123);
  EXPECT_DOUBLE_EQ(got.heave_velocity_mps, 0.31);
  EXPECT_DOUBLE_EQ(got.depth_rate_mps, -0.27);
  EXPECT_DOUBLE_EQ(got.pitch_rate_radps, 0.004);
  EXPECT_DOUBLE_EQ(got.bow_applied_rad, 0.5235987755982988);
  EXPECT_DOUBLE_EQ(got.stern_applied_rad, -0.1);
  EXPECT_TRUE(reader.take().empty()) << "take removed the sample";
}

TEST(PubSub, TakeLatestDrainsAndReturnsNewest) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), reliable(64));
  Reader<dive_VehicleState> reader(participant, topic, reliable(64));
  Writer<dive_VehicleState> writer(participant, topic, reliable(64));
  ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));

  for (std::uint64_t step = 0; step < 40; ++step) {  // more than one Reader::kBatch
    writer.write(make_state(step));
  }
  ASSERT_TRUE(writer.wait_for_acks(kMatchTimeout));
  const std::optional<dive_VehicleState> latest = reader.take_latest();
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(latest->step, 39U);
  EXPECT_FALSE(reader.take_latest().has_value());
}

TEST(PubSub, ReadLeavesSamplesTakeRemovesThem) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), reliable());
  Reader<dive_VehicleState> reader(participant, topic, reliable());
  Writer<dive_VehicleState> writer(participant, topic, reliable());
  ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));
  writer.write(make_state(7));
  ASSERT_TRUE(reader.wait_for_data(kMatchTimeout));
  EXPECT_EQ(reader.read().size(), 1U);
  EXPECT_EQ(reader.read().size(), 1U);
  EXPECT_EQ(reader.take().size(), 1U);
  EXPECT_TRUE(reader.read().empty());
}

TEST(PubSub, TransientLocalLateJoinerGetsLastDepthReference) {
  QosProfile profile = reliable(1);
  profile.durability = Durability::TransientLocal;
  Participant participant(test_domain(), kInsecure);
  Topic<dive_DepthReference> topic(participant, topic_name("reference"), profile);
  Writer<dive_DepthReference> writer(participant, topic, profile);
  for (std::uint64_t id = 1; id <= 3; ++id) {
    dive_DepthReference ref{};
    set_string(ref.vehicle_id, "sub-1");
    ref.stamp_ns = wall_clock_ns();
    ref.seq = id;
    ref.request_id = id;
    ref.target_depth_m = 10.0 * static_cast<double>(id);
    ref.command_omega_radps = 0.1;
    writer.write(ref);
  }

  Reader<dive_DepthReference> late(participant, topic, profile);  // joins after the writes
  ASSERT_TRUE(late.wait_for_data(kMatchTimeout));
  const auto refs = late.take();
  ASSERT_EQ(refs.size(), 1U) << "keep_last 1: only the last request is kept for late joiners";
  EXPECT_EQ(refs[0].request_id, 3U);
  EXPECT_DOUBLE_EQ(refs[0].target_depth_m, 30.0);
  EXPECT_DOUBLE_EQ(refs[0].command_omega_radps, 0.1);
  EXPECT_DOUBLE_EQ(refs[0].max_depth_rate_mps, 0.0);
}

TEST(PubSub, VolatileLateJoinerGetsNothing) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_DepthReference> topic(participant, topic_name("reference"), reliable(1));
  Writer<dive_DepthReference> writer(participant, topic, reliable(1));
  dive_DepthReference ref{};
  set_string(ref.vehicle_id, "sub-1");
  writer.write(ref);
  Reader<dive_DepthReference> late(participant, topic, reliable(1));
  ASSERT_TRUE(late.wait_for_writers(1, kMatchTimeout));
  EXPECT_FALSE(late.wait_for_data(100ms));
}

TEST(PubSub, RequestedDeadlineMissedWhenWriterStops) {
  QosProfile profile = reliable(1);
  profile.deadline_s = 0.05;
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), profile);
  Reader<dive_VehicleState> reader(participant, topic, profile);
  Writer<dive_VehicleState> writer(participant, topic, profile);
  ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));

  WaitSet ws(participant);
  reader.set_status_mask(Status::RequestedDeadlineMissed);
  ws.attach(reader);
  writer.write(make_state(0));
  ASSERT_TRUE(reader.wait_for_data(kMatchTimeout));
  ASSERT_EQ(reader.take().size(), 1U);

  // The writer stays alive but stops writing: the reader must report the missed deadline.
  DeadlineMissed missed;
  ASSERT_TRUE(wait_until(ws, 2s, [&] {
    missed = reader.requested_deadline_missed();
    return missed.total_count > 0;
  }));
  EXPECT_GT(missed.total_count_change, 0);
  EXPECT_NE(missed.last_instance_handle, 0U);
  EXPECT_GT(writer.offered_deadline_missed().total_count, 0U);
}

TEST(PubSub, MatchedStatusesCountPeers) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_AutopilotStatus> topic(participant, topic_name("status"), reliable());
  Writer<dive_AutopilotStatus> writer(participant, topic, reliable());
  EXPECT_EQ(writer.publication_matched().current_count, 0U);
  {
    Reader<dive_AutopilotStatus> reader(participant, topic, reliable());
    ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));
    ASSERT_TRUE(reader.wait_for_writers(1, kMatchTimeout));
    EXPECT_EQ(reader.subscription_matched().current_count, 1U);
  }
  const bool unmatched = writer.wait_for_readers(0, kMatchTimeout);
  EXPECT_TRUE(unmatched);
  EXPECT_EQ(writer.publication_matched().current_count, 0U);
}

TEST(PubSub, IncompatibleOwnershipIsReportedNotMatched) {
  QosProfile exclusive = reliable();
  exclusive.ownership = Ownership::Exclusive;
  Participant participant(test_domain(), kInsecure);
  Topic<dive_HydroplaneCommand> topic(participant, topic_name("command"), reliable());
  Reader<dive_HydroplaneCommand> reader(participant, topic, exclusive);
  WaitSet ws(participant);
  reader.set_status_mask(Status::RequestedIncompatibleQos);
  ws.attach(reader);
  Writer<dive_HydroplaneCommand> writer(participant, topic, reliable());  // shared: no match

  IncompatibleQos status;
  ASSERT_TRUE(wait_until(ws, kMatchTimeout, [&] {
    status = reader.requested_incompatible_qos();
    return status.total_count > 0;
  }));
  EXPECT_EQ(status.last_policy_id, static_cast<std::uint32_t>(DDS_OWNERSHIP_QOS_POLICY_ID));
  EXPECT_EQ(reader.subscription_matched().current_count, 0U);
}

TEST(PubSub, DescriptorsCarryNoTypeInformation) {
  // idl/CMakeLists.txt passes NO_TYPE_INFO (idlc -t): with type information, Cyclone 0.10.2 asks a
  // foreign participant whose type id differs for its type object and crashes on the reply of a
  // newer Cyclone (docs/security.md, "Foreign participants and the type-lookup crash"). Without it
  // matching is by type name and no type lookup is ever requested.
  for (const dds_topic_descriptor_t* d :
       {&TopicTraits<dive_VehicleState>::descriptor(), &TopicTraits<dive_HydroplaneCommand>::descriptor(),
        &TopicTraits<dive_DepthReference>::descriptor(), &TopicTraits<dive_AutopilotStatus>::descriptor(),
        &TopicTraits<dive_SupervisorEvent>::descriptor(), &TopicTraits<dive_OperatorRequest>::descriptor(),
        &TopicTraits<dive_PlantStatus>::descriptor()}) {
    EXPECT_EQ(d->m_flagset & DDS_TOPIC_XTYPES_METADATA, 0U) << d->m_typename;
    EXPECT_EQ(d->type_information.sz, 0U) << d->m_typename;
  }
  Participant participant(test_domain(), kInsecure);
  Topic<dive_VehicleState> topic(participant, topic_name("state"), reliable());
  dds_typeinfo_t* info = nullptr;
  EXPECT_NE(dds_get_typeinfo(topic.handle(), &info), DDS_RETCODE_OK);
  if (info != nullptr) {
    EXPECT_EQ(dds_free_typeinfo(info), DDS_RETCODE_OK);
  }
}

TEST(PubSub, StandardTopicsAndProfilesFromConfig) {
  const auto profiles = load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
  Participant participant(test_domain(), kInsecure);
  auto topic = make_topic<dive_SupervisorEvent>(participant, profiles);
  EXPECT_EQ(topic.name(), "dive/supervisor_event");
  Writer<dive_SupervisorEvent> writer(participant, topic, profile_for<dive_SupervisorEvent>(profiles));
  dive_SupervisorEvent ev{};
  set_string(ev.vehicle_id, "sub-1");
  ev.mode = dive_MODE_BACKUP;
  ev.reason = dive_REASON_COMMAND_DEADLINE;
  ev.since_ns = wall_clock_ns();
  set_string_truncated(ev.detail, std::string(300, 'x'));
  writer.write(ev);

  Reader<dive_SupervisorEvent> late(participant, topic, profile_for<dive_SupervisorEvent>(profiles));
  ASSERT_TRUE(late.wait_for_data(kMatchTimeout));
  const auto got = late.take_latest();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->mode, dive_MODE_BACKUP);
  EXPECT_EQ(got->reason, dive_REASON_COMMAND_DEADLINE);
  EXPECT_EQ(get_string(got->detail).size(), 128U);
}

}  // namespace
}  // namespace dive::dds::test
