// Heartbeat (common/node/heartbeat.hpp): rate limiting, file format, and the checker's verdicts.
#include "node/heartbeat.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace dive::node {
namespace {
using namespace std::chrono_literals;
using Clock = Heartbeat::Clock;
constexpr std::int64_t kNow = 1'800'000'000'000'000'000;  // some wall time, ns

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class HeartbeatFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("heartbeat_test." + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST(HeartbeatDue, FirstBeatThenOncePerInterval) {
  const auto t0 = Clock::time_point{} + 10s;
  EXPECT_TRUE(heartbeat_due(std::nullopt, t0, 250ms));
  EXPECT_FALSE(heartbeat_due(t0, t0, 250ms));
  EXPECT_FALSE(heartbeat_due(t0, t0 + 249ms, 250ms));
  EXPECT_TRUE(heartbeat_due(t0, t0 + 250ms, 250ms));
  EXPECT_TRUE(heartbeat_due(t0, t0 - 1ms, 250ms)) << "a time before the last beat must not stall it";
}

TEST(HeartbeatFormat, RoundTripsAndRejectsGarbage) {
  EXPECT_EQ(parse_heartbeat(format_heartbeat(kNow, 42, 7)), kNow);
  EXPECT_EQ(parse_heartbeat("dive-heartbeat 123"), 123);
  EXPECT_FALSE(parse_heartbeat(""));
  EXPECT_FALSE(parse_heartbeat("dive-heartbeat "));
  EXPECT_FALSE(parse_heartbeat("dive-heartbeat abc 1 1\n"));
  EXPECT_FALSE(parse_heartbeat("dive-heartbeat 12x 1 1\n"));
  EXPECT_FALSE(parse_heartbeat("dive-heartbeat -5 1 1\n"));
  EXPECT_FALSE(parse_heartbeat("heartbeat 123 1 1\n"));
}

TEST(HeartbeatCheck, FreshStaleFutureGarbled) {
  const std::string beat = format_heartbeat(kNow, 1, 1);
  EXPECT_TRUE(check_heartbeat_content(beat, 2.0, kNow).healthy);
  EXPECT_TRUE(check_heartbeat_content(beat, 2.0, kNow + 1'999'000'000).healthy);
  const auto stale = check_heartbeat_content(beat, 2.0, kNow + 2'001'000'000);
  EXPECT_FALSE(stale.healthy);
  EXPECT_NE(stale.message.find("stale"), std::string::npos) << stale.message;
  EXPECT_FALSE(check_heartbeat_content(beat, 2.0, kNow - 3'000'000'000).healthy) << "stamp from the future";
  EXPECT_TRUE(check_heartbeat_content(beat, 2.0, kNow - 1'000'000'000).healthy) << "small clock skew is fine";
  EXPECT_FALSE(check_heartbeat_content("", 2.0, kNow).healthy);
}

TEST_F(HeartbeatFile, DisabledWithoutPathWritesNothing) {
  Heartbeat hb;
  EXPECT_FALSE(hb.enabled());
  EXPECT_FALSE(hb.beat());
  EXPECT_EQ(hb.beats(), 0U);
}

TEST_F(HeartbeatFile, WritesAtMostOncePerIntervalAtomically) {
  const auto path = dir_ / "hb";
  Heartbeat hb(path.string(), 250ms);
  const auto t0 = Clock::time_point{} + 100s;
  EXPECT_TRUE(hb.beat(t0, kNow));
  EXPECT_EQ(parse_heartbeat(read(path)), kNow);
  EXPECT_FALSE(hb.beat(t0 + 100ms, kNow + 100'000'000)) << "inside the interval: no rewrite";
  EXPECT_EQ(parse_heartbeat(read(path)), kNow);
  EXPECT_TRUE(hb.beat(t0 + 300ms, kNow + 300'000'000));
  EXPECT_EQ(parse_heartbeat(read(path)), kNow + 300'000'000);
  EXPECT_EQ(hb.beats(), 2U);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp")) << "the temporary is renamed away";
  EXPECT_TRUE(check_heartbeat_file(path.string(), 2.0, kNow + 1'000'000'000).healthy);
  EXPECT_FALSE(check_heartbeat_file(path.string(), 2.0, kNow + 3'000'000'000).healthy);
}

TEST_F(HeartbeatFile, UnwritableDirectoryCountsFailuresAndDoesNotThrow) {
  Heartbeat hb((dir_ / "no-such-dir" / "hb").string(), 10ms);
  const auto t0 = Clock::time_point{} + 100s;
  EXPECT_FALSE(hb.beat(t0, kNow));
  EXPECT_FALSE(hb.beat(t0 + 20ms, kNow));
  EXPECT_EQ(hb.failures(), 2U);
  EXPECT_EQ(hb.beats(), 0U);
}

TEST_F(HeartbeatFile, MissingFileIsUnhealthyAndNamed) {
  const auto r = check_heartbeat_file((dir_ / "absent").string(), 2.0, kNow);
  EXPECT_FALSE(r.healthy);
  EXPECT_NE(r.message.find("absent"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace dive::node
