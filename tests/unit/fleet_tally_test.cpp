// divectl watch --fleet's counting (services/divectl/fleet_tally.hpp, sequence_tally.hpp): lost samples
// are sequence gaps per (vehicle, writer); restarts, duplicates and ownership changes are not losses.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "dds/strings.hpp"
#include "fleet_tally.hpp"
#include "sequence_tally.hpp"

namespace dive::divectl {
namespace {

constexpr std::uint64_t kPlantA = 101, kPlantB = 102, kAutopilot = 201, kBackup = 202;
constexpr std::int64_t kWatchStartNs = 1'000'000'000'000;

dive_VehicleState state(const char* id, std::uint64_t seq, std::int64_t stamp_ns, double depth_m = 1.0) {
  dive_VehicleState s{};
  dds::set_string(s.vehicle_id, id);
  s.seq = seq;
  s.stamp_ns = stamp_ns;
  s.depth_m = depth_m;
  return s;
}

dive_HydroplaneCommand command(const char* id, std::uint64_t seq) {
  dive_HydroplaneCommand c{};
  dds::set_string(c.vehicle_id, id);
  dds::set_string(c.source_id, "autopilot");
  c.seq = seq;
  c.stamp_ns = kWatchStartNs;
  return c;
}

dive_SupervisorEvent event(const char* id, std::uint64_t seq, dive_Mode mode, dive_Reason reason, std::int64_t stamp_ns) {
  dive_SupervisorEvent e{};
  dds::set_string(e.vehicle_id, id);
  e.seq = seq;
  e.mode = mode;
  e.reason = reason;
  e.stamp_ns = stamp_ns;
  e.since_ns = stamp_ns;
  return e;
}

TEST(SequenceTally, CountsMissingNumbersOnlyWithinOneWriter) {
  SequenceTally t;
  EXPECT_EQ(t.observe(kPlantA, 5), SequenceTally::Verdict::FirstOfWriter);  // joined late: no gap before it
  EXPECT_EQ(t.observe(kPlantA, 6), SequenceTally::Verdict::InOrder);
  EXPECT_EQ(t.observe(kPlantA, 9), SequenceTally::Verdict::Gap);  // 7 and 8 lost
  EXPECT_EQ(t.observe(kPlantA, 9), SequenceTally::Verdict::Duplicate);
  EXPECT_EQ(t.observe(kPlantA, 4), SequenceTally::Verdict::Duplicate);
  EXPECT_EQ(t.observe(kPlantB, 1), SequenceTally::Verdict::FirstOfWriter);  // a restarted plant
  EXPECT_EQ(t.observe(kPlantB, 2), SequenceTally::Verdict::InOrder);
  EXPECT_EQ(t.counts().samples, 7u);
  EXPECT_EQ(t.counts().gaps, 2u);
  EXPECT_EQ(t.counts().duplicates, 2u);
  EXPECT_EQ(t.counts().writers, 2u);
}

TEST(SequenceTally, RestartMeasuresTheNextRunFromItsFirstSample) {
  SequenceTally t;
  t.observe(kAutopilot, 1);
  t.restart(kAutopilot);
  EXPECT_EQ(t.observe(kAutopilot, 40), SequenceTally::Verdict::Resumed);
  EXPECT_EQ(t.observe(kAutopilot, 42), SequenceTally::Verdict::Gap);
  EXPECT_EQ(t.counts().gaps, 1u);
  EXPECT_EQ(t.counts().writers, 1u);
  EXPECT_EQ(t.restarts(), 1u);
}

TEST(FleetTally, KeepsEachVehicleApartOnOneWriter) {
  // One fleet plant process: one writer, many instances, a sequence per vehicle.
  FleetTally f({}, kWatchStartNs);
  for (std::uint64_t seq = 1; seq <= 50; ++seq) {
    const auto t = kWatchStartNs + static_cast<std::int64_t>(seq) * 20'000'000;  // 50 Hz
    f.on_state(state("sub1", seq, t), kPlantA);
    if (seq != 30) f.on_state(state("sub2", seq, t), kPlantA);  // sub2's 30th is lost
  }
  ASSERT_EQ(f.vehicles().size(), 2u);
  const auto& sub1 = f.vehicles().at("sub1");
  const auto& sub2 = f.vehicles().at("sub2");
  EXPECT_EQ(sub1.states.counts().samples, 50u);
  EXPECT_EQ(sub1.states.counts().gaps, 0u);
  EXPECT_EQ(sub2.states.counts().gaps, 1u);
  ASSERT_TRUE(sub1.state_rate_hz());
  EXPECT_NEAR(*sub1.state_rate_hz(), 50.0, 1e-9);  // 49 intervals of 20 ms
}

TEST(FleetTally, CommandOwnershipChangeIsNoLoss) {
  // Exclusive ownership: the reader sees the autopilot's commands, then (failover) only the backup's,
  // then the autopilot's again after a resume, its sequence having run on meanwhile unseen.
  FleetTally f({}, kWatchStartNs);
  for (std::uint64_t s = 1; s <= 10; ++s) f.on_command(command("sub1", s), kAutopilot);
  for (std::uint64_t s = 500; s <= 510; ++s) f.on_command(command("sub1", s), kBackup);
  for (std::uint64_t s = 60; s <= 70; ++s) f.on_command(command("sub1", s), kAutopilot);
  f.on_command(command("sub1", 72), kAutopilot);  // one real loss while it owns
  const auto& v = f.vehicles().at("sub1");
  EXPECT_EQ(v.commands.counts().gaps, 1u);
  EXPECT_EQ(v.commands.counts().writers, 2u);
  EXPECT_EQ(v.command_owner_changes, 2u);
}

TEST(FleetTally, ModeIsTheNewestEventAndHistoryIsMarked) {
  FleetTally f({}, kWatchStartNs);
  // Replayed history (stamped before the watch), the second burst first, then a live change.
  f.on_event(event("sub3", 2, dive_MODE_BACKUP, dive_REASON_LIVELINESS_LOST, kWatchStartNs - 10), 7);
  f.on_event(event("sub3", 1, dive_MODE_NOMINAL, dive_REASON_NONE, kWatchStartNs - 20), 7);
  const auto& v = f.vehicles().at("sub3");
  ASSERT_TRUE(v.mode);
  EXPECT_EQ(v.mode->mode, dive_MODE_BACKUP);
  f.on_event(event("sub3", 3, dive_MODE_NOMINAL, dive_REASON_OPERATOR_RESUME, kWatchStartNs + 5), 7);
  EXPECT_EQ(v.mode->mode, dive_MODE_NOMINAL);
  EXPECT_EQ(v.mode->reason, dive_REASON_OPERATOR_RESUME);
  ASSERT_EQ(v.mode_changes.size(), 3u);
  EXPECT_TRUE(v.mode_changes[0].before_watch);
  EXPECT_FALSE(v.mode_changes[2].before_watch);
  EXPECT_EQ(v.events.counts().duplicates, 1u);  // seq 1 after 2 from the same writer: reordered, not lost
  EXPECT_EQ(v.events.counts().gaps, 0u);
}

TEST(FleetTally, FilterListsEveryWatchedVehicleAndIgnoresOthers) {
  FleetTally f({"sub1", "sub9"}, kWatchStartNs);
  f.on_state(state("sub1", 1, kWatchStartNs), kPlantA);
  f.on_state(state("sub2", 1, kWatchStartNs), kPlantA);
  ASSERT_EQ(f.vehicles().size(), 2u);
  EXPECT_EQ(f.vehicles().at("sub9").valid_states, 0u);  // listed, never heard of
  EXPECT_EQ(f.ignored_samples(), 1u);
}

TEST(FleetTally, MalformedSamplesAreCountedNotUsed) {
  FleetTally f({}, kWatchStartNs);
  dive_VehicleState unterminated = state("sub1", 1, kWatchStartNs);
  std::memset(unterminated.vehicle_id, 'x', sizeof unterminated.vehicle_id);  // no NUL
  f.on_state(unterminated, kPlantA);
  EXPECT_EQ(f.bad_vehicle_id_samples(), 1u);
  EXPECT_TRUE(f.vehicles().empty());
  f.on_state(state("sub1", 1, kWatchStartNs, std::numeric_limits<double>::quiet_NaN()), kPlantA);
  const auto& v = f.vehicles().at("sub1");
  EXPECT_EQ(v.invalid_samples, 1u);
  EXPECT_EQ(v.states.counts().samples, 1u);  // it arrived: its seq counts
  EXPECT_FALSE(v.depth_m);
}

}  // namespace
}  // namespace dive::divectl
