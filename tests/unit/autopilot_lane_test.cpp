// dive-autopilot's lane (services/dive-autopilot/autopilot_lane.hpp) refusing what docs/wire-validation.md
// says it refuses: a stamp ahead of its clock beyond the skew bound, a seq that does not move forward
// from the same writer, a state step going back; and accepting what it must: a new writer from seq 1, a
// restarted plant (a new writer whose time goes back: TIME_RESET), the watchdog's re-send to a restarted
// autopilot. Driven without DDS, with the shipped configuration, as the service drives it.
#include "autopilot_lane.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "config/config_loader.hpp"
#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"

namespace dive::autopilot {
namespace {

constexpr char kVehicle[] = "sub1";
constexpr std::int64_t kNowNs = 1'700'000'000'000'000'000;  // a wall clock well after the epoch
constexpr std::int64_t kSecondNs = 1'000'000'000;
constexpr SampleOrigin kOperator{0x11, 1}, kOtherOperator{0x12, 1}, kWatchdog{0x21, 1};
constexpr SampleOrigin kPlant{0x31, 2}, kRestartedPlant{0x32, 2};
constexpr double kPlantDtS = 0.02;  // the shipped 50 Hz plant

class LaneTest : public ::testing::Test {
 protected:
  LaneTest()
      : sim_(config::load_sim_config(DIVE_CONFIG_DIR)),
        svc_(node::load_service_config(DIVE_CONFIG_DIR)),
        skew_ns_(node::stamp_limits(svc_.wire.max_clock_skew_s).max_clock_skew_ns),
        lane_(kVehicle, "l1", make_depth_autopilot(sim_, svc_.autopilot), svc_.autopilot,
              node::WireLimits{sim_.plant.plane_limit_deg * model::kRadPerDeg},
              node::stamp_limits(svc_.wire.max_clock_skew_s), false) {}

  static dive_DepthReference reference(std::uint64_t seq, std::uint64_t request_id, double target_m,
                                       std::int64_t stamp_ns = kNowNs) {
    dive_DepthReference r{};
    dds::set_string(r.vehicle_id, kVehicle);
    r.seq = seq;
    r.request_id = request_id;
    r.stamp_ns = stamp_ns;
    r.target_depth_m = target_m;
    return r;
  }
  static dive_VehicleState state(std::uint64_t seq, std::uint64_t step, std::int64_t stamp_ns = kNowNs) {
    dive_VehicleState s{};
    dds::set_string(s.vehicle_id, kVehicle);
    s.seq = seq;
    s.step = step;
    s.sim_time_s = static_cast<double>(step) * kPlantDtS;
    s.stamp_ns = stamp_ns;
    return s;
  }
  static dive_SupervisorEvent event(std::uint64_t seq, dive_Mode mode, std::int64_t stamp_ns = kNowNs) {
    dive_SupervisorEvent e{};
    dds::set_string(e.vehicle_id, kVehicle);
    e.seq = seq;
    e.mode = mode;
    e.reason = dive_REASON_NONE;
    e.stamp_ns = stamp_ns;
    e.since_ns = stamp_ns;
    return e;
  }
  // The status the lane answers the next plant state with (its mission, rejects, mode, resets).
  const dive_AutopilotStatus& answer() {
    ++plant_seq_;
    ++plant_step_;
    EXPECT_TRUE(lane_.on_state(state(plant_seq_, plant_step_), kNowNs, kPlant));
    lane_.status_written();
    return lane_.status();
  }

  sim::SimConfig sim_;
  node::ServiceConfig svc_;
  std::int64_t skew_ns_;
  AutopilotLane lane_;
  std::uint64_t plant_seq_ = 0, plant_step_ = 0;
};

TEST_F(LaneTest, FutureStampedReferenceRejectedWithItsReason) {
  ASSERT_GT(skew_ns_, 0);
  lane_.on_reference(reference(1, 501, 10.0, kNowNs + skew_ns_ + kSecondNs), kNowNs, kOperator);
  const auto& st = answer();
  EXPECT_EQ(st.reference_rejected_count, 1u);
  EXPECT_EQ(st.rejected_request_id, 501u);
  const std::string why = dds::get_string(st.last_reject_reason);
  EXPECT_NE(why.find("stamp_ns is"), std::string::npos) << why;
  EXPECT_NE(why.find("ahead of the receiver's clock"), std::string::npos) << why;
  EXPECT_FALSE(st.has_mission);
  EXPECT_EQ(lane_.invalid_samples(), 1u);

  // The refused sample was not remembered as the writer's last: its seq 1 again, stamped within the skew
  // bound (a clock slightly ahead is allowed), is the mission.
  lane_.on_reference(reference(1, 502, 10.0, kNowNs + skew_ns_), kNowNs, kOperator);
  const auto& after = answer();
  EXPECT_TRUE(after.has_mission);
  EXPECT_EQ(after.reference_request_id, 502u);
  EXPECT_NEAR(after.target_depth_m, 10.0, 1e-9);
  EXPECT_EQ(after.reference_rejected_count, 1u);
}

TEST_F(LaneTest, ReferenceStampBeforeTheEpochRejected) {
  lane_.on_reference(reference(1, 7, 10.0, -1), kNowNs, kOperator);
  const auto& st = answer();
  EXPECT_EQ(st.reference_rejected_count, 1u);
  EXPECT_NE(dds::get_string(st.last_reject_reason).find("before the Unix epoch"), std::string::npos);
  EXPECT_FALSE(st.has_mission);
}

TEST_F(LaneTest, ReferenceSeqGoingBackFromTheSameWriterRejectedNewWriterFromOneAccepted) {
  lane_.on_reference(reference(5, 100, 10.0), kNowNs, kOperator);
  ASSERT_EQ(answer().reference_request_id, 100u);

  // The same writer, seq 4 after 5: refused, the mission stays.
  lane_.on_reference(reference(4, 101, 20.0), kNowNs, kOperator);
  auto st = answer();
  EXPECT_EQ(st.reference_rejected_count, 1u);
  EXPECT_EQ(st.rejected_request_id, 101u);
  const std::string why = dds::get_string(st.last_reject_reason);
  EXPECT_NE(why.find("seq 4 not above the writer's last 5"), std::string::npos) << why;
  EXPECT_EQ(st.reference_request_id, 100u);
  EXPECT_NEAR(st.target_depth_m, 10.0, 1e-9);

  // The same seq again (a replay) is refused too.
  lane_.on_reference(reference(5, 102, 20.0), kNowNs, kOperator);
  st = answer();
  EXPECT_EQ(st.reference_rejected_count, 2u);
  EXPECT_NEAR(st.target_depth_m, 10.0, 1e-9);

  // Another writer (a new divectl) starts at seq 1 and is accepted; the first writer moves on from 5.
  lane_.on_reference(reference(1, 103, 20.0), kNowNs, kOtherOperator);
  st = answer();
  EXPECT_EQ(st.reference_request_id, 103u);
  EXPECT_NEAR(st.target_depth_m, 20.0, 1e-9);
  lane_.on_reference(reference(6, 104, 15.0), kNowNs, kOperator);
  st = answer();
  EXPECT_EQ(st.reference_request_id, 104u);
  EXPECT_NEAR(st.target_depth_m, 15.0, 1e-9);
  EXPECT_EQ(st.reference_rejected_count, 2u);
  EXPECT_EQ(lane_.invalid_samples(), 2u);
}

TEST_F(LaneTest, WatchdogResendToARestartedAutopilotAccepted) {
  // A restarted autopilot is a new lane: the watchdog's writer, whatever seq it has reached, is new to it.
  auto resend = reference(37, 900, 9.144);
  resend.mission_resend = true;
  lane_.on_reference(resend, kNowNs, kWatchdog);
  auto st = answer();
  EXPECT_TRUE(st.has_mission);
  EXPECT_EQ(st.reference_request_id, 900u);
  EXPECT_EQ(st.reference_rejected_count, 0u);
  // Its next re-send (numbered among the watchdog's own writes) is ignored for having a mission, not refused.
  resend.seq = 38;
  resend.target_depth_m = 20.0;
  lane_.on_reference(resend, kNowNs, kWatchdog);
  st = answer();
  EXPECT_EQ(st.reference_rejected_count, 0u);
  EXPECT_NEAR(st.target_depth_m, 9.144, 1e-9);
  EXPECT_EQ(lane_.invalid_samples(), 0u);
}

TEST_F(LaneTest, StateStepGoingBackDroppedRepublishAcceptedRestartedPlantIsATimeReset) {
  ASSERT_TRUE(lane_.on_state(state(1, 0), kNowNs, kPlant));
  ASSERT_TRUE(lane_.on_state(state(2, 1), kNowNs, kPlant));
  // A lockstep republish: the same step with a new seq, answered.
  EXPECT_TRUE(lane_.on_state(state(3, 1), kNowNs, kPlant));
  // The same writer, a new seq, but step 0 after 1: dropped, not answered.
  EXPECT_FALSE(lane_.on_state(state(4, 0), kNowNs, kPlant));
  EXPECT_EQ(lane_.invalid_samples(), 1u);
  // A seq not moving forward: dropped.
  EXPECT_FALSE(lane_.on_state(state(3, 2), kNowNs, kPlant));
  EXPECT_EQ(lane_.invalid_samples(), 2u);
  for (std::uint64_t step = 2; step < 50; ++step) ASSERT_TRUE(lane_.on_state(state(step + 3, step), kNowNs, kPlant));
  EXPECT_EQ(lane_.status().time_reset_count, 0u);
  // A restarted plant: a new writer whose seq and step start again and whose time goes back.
  ASSERT_TRUE(lane_.on_state(state(1, 0), kNowNs, kRestartedPlant));
  EXPECT_EQ(lane_.status().time_reset_count, 1u);
  EXPECT_TRUE(lane_.on_state(state(2, 1), kNowNs, kRestartedPlant));
  EXPECT_EQ(lane_.invalid_samples(), 2u);
}

TEST_F(LaneTest, FutureStampedStateDropped) {
  EXPECT_FALSE(lane_.on_state(state(1, 0, kNowNs + skew_ns_ + 1), kNowNs, kPlant));
  EXPECT_EQ(lane_.invalid_samples(), 1u);
  EXPECT_TRUE(lane_.on_state(state(1, 0, kNowNs + skew_ns_), kNowNs, kPlant));
}

TEST_F(LaneTest, SupervisorEventCheckedForStampsAndSeq) {
  ASSERT_TRUE(answer().in_control);
  // BACKUP stamped in the future: dropped, the law keeps the planes.
  lane_.on_mode(event(1, dive_MODE_BACKUP, kNowNs + skew_ns_ + kSecondNs), kNowNs, kWatchdog);
  EXPECT_TRUE(answer().in_control);
  EXPECT_EQ(lane_.invalid_samples(), 1u);
  // since_ns ahead of the clock: dropped as well.
  auto e = event(1, dive_MODE_BACKUP);
  e.since_ns = kNowNs + skew_ns_ + kSecondNs;
  lane_.on_mode(e, kNowNs, kWatchdog);
  EXPECT_TRUE(answer().in_control);
  EXPECT_EQ(lane_.invalid_samples(), 2u);
  // A sound BACKUP: the law tracks the backup.
  lane_.on_mode(event(2, dive_MODE_BACKUP), kNowNs, kWatchdog);
  EXPECT_FALSE(answer().in_control);
  // NOMINAL with a seq going back from the same writer: dropped, still tracking.
  lane_.on_mode(event(1, dive_MODE_NOMINAL), kNowNs, kWatchdog);
  EXPECT_FALSE(answer().in_control);
  EXPECT_EQ(lane_.invalid_samples(), 3u);
  lane_.on_mode(event(3, dive_MODE_NOMINAL), kNowNs, kWatchdog);
  EXPECT_TRUE(answer().in_control);
}

}  // namespace
}  // namespace dive::autopilot
