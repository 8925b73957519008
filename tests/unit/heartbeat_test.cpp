// Heartbeat (common/node/heartbeat.hpp): rate limiting, file format, and the checker's verdicts.
#include "node/heartbeat.hpp"

#include "node/credential_expiry.hpp"

#include <algorithm>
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

// An identity's remaining validity, as the healthcheck and divectl status report it (30-day warning).
constexpr std::int64_t kNowUnixS = 1'798'000'000;
constexpr std::int64_t kDayS = 86'400;

SecurityIdentity identity_ending_in(double days) {
  SecurityIdentity id;
  id.enclave = "plant";
  id.not_after_unix_s = kNowUnixS + static_cast<std::int64_t>(days * kDayS);
  id.warning_days = 30.0;
  return id;
}

TEST(CredentialExpiry, WarnsWithinTheWarningDaysAndNotBefore) {
  const auto year = judge_expiry(identity_ending_in(365), kNowUnixS);
  EXPECT_FALSE(year.warning);
  EXPECT_FALSE(year.expired);
  EXPECT_DOUBLE_EQ(year.days_left, 365.0);
  EXPECT_FALSE(judge_expiry(identity_ending_in(30.5), kNowUnixS).warning);
  const auto soon = judge_expiry(identity_ending_in(10), kNowUnixS);
  EXPECT_TRUE(soon.warning);
  EXPECT_NE(soon.text.find("WARNING: identity plant expires"), std::string::npos) << soon.text;
  EXPECT_NE(soon.text.find("in 10.0 days"), std::string::npos) << soon.text;
  const auto gone = judge_expiry(identity_ending_in(-2), kNowUnixS);
  EXPECT_TRUE(gone.expired);
  EXPECT_FALSE(gone.warning);
  EXPECT_NE(gone.text.find("EXPIRED"), std::string::npos) << gone.text;
}

TEST(CredentialExpiry, SecurityLineRoundTripsAndRejectsGarbage) {
  const auto id = identity_ending_in(10);
  const auto back = parse_security_line(format_security_line(id) + "\n");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->enclave, "plant");
  EXPECT_EQ(back->not_after_unix_s, id.not_after_unix_s);
  EXPECT_DOUBLE_EQ(back->warning_days, 30.0);
  SecurityIdentity insecure;
  insecure.insecure = true;
  ASSERT_TRUE(parse_security_line(format_security_line(insecure)));
  EXPECT_TRUE(parse_security_line(format_security_line(insecure))->insecure);
  EXPECT_FALSE(parse_security_line("identity plant"));
  EXPECT_FALSE(parse_security_line("identity plant 12 30 extra"));
  EXPECT_FALSE(parse_security_line("secure"));
}

TEST(CredentialExpiry, HealthcheckShowsTheWarningAndFailsAnExpiredIdentity) {
  const std::int64_t now_ns = kNowUnixS * 1'000'000'000;
  const auto warned = check_heartbeat_content(format_heartbeat(now_ns, 1, 1, format_security_line(identity_ending_in(10))),
                                              2.0, now_ns);
  EXPECT_TRUE(warned.healthy) << warned.message;
  EXPECT_NE(warned.message.find("WARNING: identity plant expires"), std::string::npos) << warned.message;
  const auto expired = check_heartbeat_content(format_heartbeat(now_ns, 1, 1, format_security_line(identity_ending_in(-1))),
                                               2.0, now_ns);
  EXPECT_FALSE(expired.healthy) << expired.message;
  EXPECT_NE(expired.message.find("EXPIRED: identity plant"), std::string::npos) << expired.message;
  SecurityIdentity insecure;
  insecure.insecure = true;
  const auto open = check_heartbeat_content(format_heartbeat(now_ns, 1, 1, format_security_line(insecure)), 2.0, now_ns);
  EXPECT_TRUE(open.healthy);
  EXPECT_NE(open.message.find("INSECURE"), std::string::npos) << open.message;
}

}  // namespace
}  // namespace dive::node

TEST(HeartbeatRefusal, AProgramHoldingOnABadCredentialIsUnhealthyAndSaysWhy) {
  const std::string why = "dive-plant: /ks/enclaves/plant/cert.pem: expired (notAfter 2021-01-01)";
  const auto content = dive::node::format_refusal(why + "\nsecond line");
  EXPECT_EQ(std::count(content.begin(), content.end(), '\n'), 1) << "one line, as the checker prints it";
  // Unhealthy at any age: a refusal is no heartbeat, and it must never pass for a fresh one.
  for (const double max_age_s : {2.0, 3600.0}) {
    const auto r = dive::node::check_heartbeat_content(content, max_age_s, 1'700'000'000'000'000'000);
    EXPECT_FALSE(r.healthy);
    EXPECT_NE(r.message.find("refused to start: " + why), std::string::npos) << r.message;
  }
}
