// Wire validation (node/wire.hpp): every received field, whoever sent it. Pure functions on samples.
#include "node/wire.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace dive::node {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 3.14159265358979323846 / 180.0;
const WireLimits kLimits{30.0 * kDeg};

template <std::size_t N>
void put(char (&dst)[N], const char* s) {
  std::strncpy(dst, s, N);  // the test writes NUL-less or non-UTF-8 contents on purpose below
}

dive_VehicleState good_state() {
  dive_VehicleState s{};
  put(s.vehicle_id, "sub-1");
  s.sim_time_s = 12.5;
  s.depth_m = 10.0;
  s.bow_applied_rad = -30.0 * kDeg;  // saturated exactly at the limit: valid
  s.stern_applied_rad = 30.0 * kDeg;
  return s;
}

// What a realtime plant at 50 Hz reports after 1000 s: step 50 000, one change of source.
dive_PlantStatus good_plant_status() {
  dive_PlantStatus p{};
  put(p.vehicle_id, "sub-1");
  put(p.command_source, "l1");
  p.rate_hz = 50.0;
  p.time_multiplier = 1.0;
  p.step = 50000;
  p.sim_time_s = 50000 * (1.0 / 50.0);  // as the plant computes it: step * dt
  p.overruns = 3;
  p.command_source_changes = 1;
  p.source_changed_ns = 1'700'000'000'000'000'000;
  p.source_changed_step = 1;
  p.sensor_dropped = 50001;  // every measurement dropped: the most there can be
  return p;
}

TEST(Utf8, AcceptsValidAndRefusesMalformed) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("l1 backup"));
  EXPECT_TRUE(valid_utf8("\xC3\xA9t\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\xA2"));  // été € 🚢
  EXPECT_FALSE(valid_utf8("\xFF"));
  EXPECT_FALSE(valid_utf8("\xC3"));            // truncated
  EXPECT_FALSE(valid_utf8("\xC0\xAF"));        // overlong '/'
  EXPECT_FALSE(valid_utf8("\xED\xA0\x80"));    // surrogate U+D800
  EXPECT_FALSE(valid_utf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(valid_utf8("\x80"));            // lone continuation
}

TEST(Utf8, SanitizedReplacesOnlyTheBadBytes) {
  EXPECT_EQ(sanitized_utf8("ok"), "ok");
  EXPECT_EQ(sanitized_utf8("a\xFF" "b"), "a?b");
  EXPECT_EQ(sanitized_utf8("\xC3\xA9\xC3"), "\xC3\xA9?");
  EXPECT_TRUE(valid_utf8(sanitized_utf8("\xC0\xAF\xED\xA0\x80")));
}

TEST(Utf8, FixedBufferWithoutNulIsInvalidAndSanitizedStopsAtItsEnd) {
  char buf[4];
  std::memcpy(buf, "abcd", 4);
  EXPECT_FALSE(valid_string(buf));
  EXPECT_EQ(sanitized(buf), "abcd");
}

TEST(VehicleStateValidation, GoodStateIsValid) { EXPECT_EQ(invalid_reason(good_state(), kLimits), ""); }

TEST(VehicleStateValidation, EachBadFieldIsNamed) {
  auto expect_bad = [](auto mutate, const char* field) {
    auto s = good_state();
    mutate(s);
    const auto why = invalid_reason(s, kLimits);
    EXPECT_NE(why.find(field), std::string::npos) << "got '" << why << "' for " << field;
  };
  expect_bad([](auto& s) { s.sim_time_s = -1.0; }, "sim_time_s");
  expect_bad([](auto& s) { s.sim_time_s = kNaN; }, "sim_time_s");
  expect_bad([](auto& s) { s.sim_time_s = kInf; }, "sim_time_s");
  expect_bad([](auto& s) { s.depth_m = kNaN; }, "depth_m");
  expect_bad([](auto& s) { s.depth_m = 1e6; }, "depth_m");
  expect_bad([](auto& s) { s.pitch_rad = 4.0; }, "pitch_rad");
  expect_bad([](auto& s) { s.heave_velocity_mps = kInf; }, "heave_velocity_mps");
  expect_bad([](auto& s) { s.depth_rate_mps = -1e3; }, "depth_rate_mps");
  expect_bad([](auto& s) { s.pitch_rate_radps = kNaN; }, "pitch_rate_radps");
  expect_bad([](auto& s) { s.bow_applied_rad = 30.5 * kDeg; }, "bow_applied_rad");
  expect_bad([](auto& s) { s.stern_applied_rad = -31.0 * kDeg; }, "stern_applied_rad");
  expect_bad([](auto& s) { put(s.vehicle_id, "sub\xFF"); }, "vehicle_id");
  expect_bad([](auto& s) { std::memset(s.vehicle_id, 'x', sizeof s.vehicle_id); }, "vehicle_id");
}

TEST(CommandValidation, RangesAndStrings) {
  dive_HydroplaneCommand c{};
  put(c.vehicle_id, "sub-1");
  put(c.source_id, "l1");
  c.bow_rad = 40.0 * kDeg;  // beyond saturation but a real command: the plant clips it
  EXPECT_EQ(invalid_reason(c), "");
  c.bow_rad = kNaN;
  EXPECT_NE(invalid_reason(c).find("bow_rad"), std::string::npos);
  c.bow_rad = 0.0;
  c.stern_rad = 100.0;
  EXPECT_NE(invalid_reason(c).find("stern_rad"), std::string::npos);
  c.stern_rad = 0.0;
  put(c.source_id, "\xC3");
  EXPECT_NE(invalid_reason(c).find("source_id"), std::string::npos);
}

TEST(EnumValidation, OutOfRangeModeReasonKindRefused) {
  dive_SupervisorEvent e{};
  put(e.vehicle_id, "sub-1");
  e.mode = dive_MODE_SAFE;
  e.reason = dive_REASON_TIME_RESET;
  EXPECT_EQ(invalid_reason(e), "");
  e.mode = static_cast<dive_Mode>(3);
  EXPECT_NE(invalid_reason(e).find("mode"), std::string::npos);
  e.mode = dive_MODE_NOMINAL;
  e.reason = static_cast<dive_Reason>(13);
  EXPECT_NE(invalid_reason(e).find("reason"), std::string::npos);
  e.reason = static_cast<dive_Reason>(-1);
  EXPECT_NE(invalid_reason(e), "");

  dive_OperatorRequest r{};
  put(r.vehicle_id, "sub-1");
  r.kind = dive_OPERATOR_RESUME;
  EXPECT_EQ(invalid_reason(r), "");
  r.kind = static_cast<dive_OperatorRequestKind>(7);
  EXPECT_NE(invalid_reason(r).find("kind"), std::string::npos);
}

TEST(ReferenceAndStatusValidation, NonFiniteAndUnknownBitsRefused) {
  dive_DepthReference d{};
  put(d.vehicle_id, "sub-1");
  d.target_depth_m = 30.0;
  EXPECT_EQ(invalid_reason(d), "");
  d.target_depth_m = kNaN;
  EXPECT_NE(invalid_reason(d).find("target_depth_m"), std::string::npos);
  d.target_depth_m = 30.0;
  d.max_depth_rate_mps = -1.0;
  EXPECT_NE(invalid_reason(d).find("max_depth_rate_mps"), std::string::npos);

  dive_AutopilotStatus s{};
  put(s.vehicle_id, "sub-1");
  s.at_projection_bound = dive_BOUND_MU_1;
  s.prediction_error_norm = kNaN;  // the watchdog's evidence of divergence: kept, not refused
  EXPECT_EQ(invalid_reason(s), "");
  s.at_projection_bound = 0x40;
  EXPECT_NE(invalid_reason(s).find("at_projection_bound"), std::string::npos);
  s.at_projection_bound = 0;
  s.target_depth_m = kInf;
  EXPECT_NE(invalid_reason(s).find("target_depth_m"), std::string::npos);

  auto p = good_plant_status();
  EXPECT_EQ(invalid_reason(p), "");
  put(p.command_source, "\xFF\xFE");
  EXPECT_NE(invalid_reason(p).find("command_source"), std::string::npos);
}

TEST(PlantStatusValidation, EachBadFieldIsNamed) {
  EXPECT_EQ(invalid_reason(good_plant_status()), "");
  auto expect_bad = [](auto mutate, const char* field) {
    auto p = good_plant_status();
    mutate(p);
    const auto why = invalid_reason(p);
    EXPECT_NE(why.find(field), std::string::npos) << "got '" << why << "' for " << field;
  };
  // Outside what services.yaml can configure (plant.rate_hz [1, 1000] Hz, time_multiplier [0.01, 1000]).
  expect_bad([](auto& p) { p.rate_hz = 0.0; }, "rate_hz");
  expect_bad([](auto& p) { p.rate_hz = 0.5; }, "rate_hz");
  expect_bad([](auto& p) { p.rate_hz = 1001.0; }, "rate_hz");
  expect_bad([](auto& p) { p.rate_hz = kNaN; }, "rate_hz");
  expect_bad([](auto& p) { p.time_multiplier = 0.0; }, "time_multiplier");
  expect_bad([](auto& p) { p.time_multiplier = -1.0; }, "time_multiplier");
  expect_bad([](auto& p) { p.time_multiplier = 2000.0; }, "time_multiplier");
  expect_bad([](auto& p) { p.time_multiplier = kInf; }, "time_multiplier");
  // 1000 s at 50 Hz is step 50 000: a status saying 1000.02 s (one step more) contradicts itself.
  expect_bad([](auto& p) { p.sim_time_s = 1000.02; }, "sim_time_s");
  expect_bad([](auto& p) { p.sim_time_s = -1.0; }, "sim_time_s");
  expect_bad([](auto& p) { p.overruns = 50001; }, "overruns");
  expect_bad([](auto& p) { p.lockstep = true; }, "overruns");  // lockstep has no deadline to overrun
  expect_bad([](auto& p) { p.source_changed_step = 50001; }, "source_changed_step");
  expect_bad([](auto& p) { p.sensor_dropped = 50002; }, "sensor_dropped");
  expect_bad([](auto& p) { p.source_changed_ns = 0; }, "command_source_changes");
  expect_bad([](auto& p) { p.command_source_changes = 0; }, "command_source_changes");
  expect_bad([](auto& p) { p.foreign_command_writers = 1; }, "foreign_command_writers");
  expect_bad([](auto& p) { p.holding = true; }, "holding");
  expect_bad([](auto& p) { p.watchdog_writers = 2; }, "watchdog_writers");
  expect_bad([](auto& p) { std::memset(p.previous_command_source, 'x', sizeof p.previous_command_source); },
             "previous_command_source");
}

TEST(PlantStatusValidation, WhatThePlantReportsIsValid) {
  // A fresh plant: nothing stepped, nothing changed.
  dive_PlantStatus fresh{};
  put(fresh.vehicle_id, "sub-1");
  fresh.rate_hz = 1000.0;
  fresh.time_multiplier = 0.01;
  EXPECT_EQ(invalid_reason(fresh), "");
  // Lockstep at a hold point with the watchdog's two writers, a timed-out command and a foreign writer.
  auto p = good_plant_status();
  p.lockstep = true;
  p.overruns = 0;
  p.holding = true;
  p.watchdog_writers = 2;
  p.command_timed_out = true;  // a plant that never had a command is timed out with no timeout counted
  p.commands_foreign = 1;
  p.foreign_command_writers = 1;
  EXPECT_EQ(invalid_reason(p), "");
  // A day at 1000 Hz: step * (1 / rate) and step / rate differ by rounding only.
  p.rate_hz = 1000.0;
  p.step = 86'400'000;
  p.sim_time_s = static_cast<double>(p.step) * (1.0 / 1000.0);
  EXPECT_EQ(invalid_reason(p), "");
}

constexpr std::int64_t kNowNs = 1'700'000'000'000'000'000;  // the receiver's wall clock
constexpr std::int64_t kSecondNs = 1'000'000'000;
const StampLimits kSkew = stamp_limits(1.0);

TEST(StampValidation, SkewBoundFromSeconds) {
  EXPECT_EQ(stamp_limits(1.0).max_clock_skew_ns, kSecondNs);
  EXPECT_EQ(stamp_limits(0.001).max_clock_skew_ns, 1'000'000);
}

TEST(StampValidation, FutureBeyondSkewRefusedWithinAcceptedPastAlwaysAccepted) {
  dive_DepthReference r{};
  r.stamp_ns = kNowNs + 2 * kSecondNs;  // a reference from 2 s in the future
  const auto why = stamp_reason(r, kNowNs, kSkew);
  EXPECT_NE(why.find("stamp_ns is 2.000 s ahead"), std::string::npos) << why;
  r.stamp_ns = kNowNs + kSecondNs + 1;  // 1 ns beyond the bound
  EXPECT_NE(stamp_reason(r, kNowNs, kSkew), "");
  r.stamp_ns = kNowNs + kSecondNs;  // exactly at the bound: a clock 1 s ahead is tolerated
  EXPECT_EQ(stamp_reason(r, kNowNs, kSkew), "");
  r.stamp_ns = kNowNs + kSecondNs / 2;
  EXPECT_EQ(stamp_reason(r, kNowNs, kSkew), "");
  r.stamp_ns = kNowNs - 3600 * kSecondNs;  // an hour old: stale is the autopilot's verdict, not this one
  EXPECT_EQ(stamp_reason(r, kNowNs, kSkew), "");
  r.stamp_ns = 0;
  EXPECT_EQ(stamp_reason(r, kNowNs, kSkew), "");
  r.stamp_ns = -1;
  EXPECT_NE(stamp_reason(r, kNowNs, kSkew).find("before the Unix epoch"), std::string::npos);
}

TEST(StampValidation, EveryTopicAndEveryWallClockField) {
  const std::int64_t future = kNowNs + 5 * kSecondNs;
  dive_VehicleState s{};
  s.stamp_ns = future;
  s.sim_time_s = 1e6;  // simulated time far ahead of wall time (lockstep): not a stamp, never refused here
  EXPECT_NE(stamp_reason(s, kNowNs, kSkew), "");
  dive_HydroplaneCommand c{};
  c.stamp_ns = future;
  EXPECT_NE(stamp_reason(c, kNowNs, kSkew), "");
  dive_AutopilotStatus a{};
  a.stamp_ns = future;
  EXPECT_NE(stamp_reason(a, kNowNs, kSkew), "");
  dive_OperatorRequest q{};
  q.stamp_ns = future;
  EXPECT_NE(stamp_reason(q, kNowNs, kSkew), "");
  dive_SupervisorEvent e{};
  e.stamp_ns = kNowNs;
  e.since_ns = future;
  EXPECT_NE(stamp_reason(e, kNowNs, kSkew).find("since_ns"), std::string::npos);
  auto p = good_plant_status();
  p.stamp_ns = kNowNs;
  p.source_changed_ns = future;
  EXPECT_NE(stamp_reason(p, kNowNs, kSkew).find("source_changed_ns"), std::string::npos);
  p.source_changed_ns = 0;  // never changed
  EXPECT_EQ(stamp_reason(p, kNowNs, kSkew), "");
  s.stamp_ns = kNowNs;
  EXPECT_EQ(stamp_reason(s, kNowNs, kSkew), "");
}

}  // namespace
}  // namespace dive::node
