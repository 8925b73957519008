// WaitSet, guard/read conditions, SIGINT handling, errors and string helpers.
#include "dds/dive_topics.hpp"
#include "dds/error.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <thread>
#include <type_traits>

namespace dive::dds::test {
namespace {

static_assert(!std::is_copy_constructible_v<Participant> && std::is_nothrow_move_constructible_v<Participant>);
static_assert(!std::is_copy_assignable_v<Writer<dive_VehicleState>>);
static_assert(std::is_move_assignable_v<Reader<dive_VehicleState>>);

TEST(WaitSet, TimesOutWithNothingTriggered) {
  Participant participant(test_domain(), kInsecure);
  WaitSet ws(participant);
  const auto r = ws.wait(10ms);
  EXPECT_TRUE(r.timed_out());
  EXPECT_FALSE(r.woken);
}

TEST(WaitSet, ReadConditionTriggersOnDataAndNamesIt) {
  Participant participant(test_domain(), kInsecure);
  Topic<dive_OperatorRequest> topic(participant, topic_name("operator"), reliable());
  Reader<dive_OperatorRequest> reader(participant, topic, reliable());
  Writer<dive_OperatorRequest> writer(participant, topic, reliable());
  ReadCondition ready(reader);
  WaitSet ws(participant);
  ws.attach(ready);
  ASSERT_TRUE(writer.wait_for_readers(1, kMatchTimeout));

  dive_OperatorRequest req{};
  set_string(req.vehicle_id, "sub-1");
  req.kind = dive_OPERATOR_RESUME;
  req.request_id = 99;
  writer.write(req);
  const auto r = ws.wait(kMatchTimeout);
  ASSERT_TRUE(r.contains(ready));
  EXPECT_FALSE(r.woken);
  const auto got = reader.take();
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].request_id, 99U);
  EXPECT_EQ(got[0].kind, dive_OPERATOR_RESUME);
  EXPECT_TRUE(ws.wait(10ms).timed_out()) << "taken samples no longer trigger the condition";
}

TEST(WaitSet, WakeFromAnotherThreadEndsAnInfiniteWait) {
  Participant participant(test_domain(), kInsecure);
  WaitSet ws(participant);
  std::thread waker([&ws] { ws.wake(); });
  const auto r = ws.wait(kInfinite);
  waker.join();
  EXPECT_TRUE(r.woken);
  EXPECT_TRUE(ws.woken());
  ws.clear_wake();
  EXPECT_FALSE(ws.woken());
  EXPECT_TRUE(ws.wait(10ms).timed_out());
}

TEST(WaitSet, SigintWakesTheWaitSet) {
  Participant participant(test_domain(), kInsecure);
  WaitSet ws(participant);
  {
    ShutdownSignal shutdown(ws);
    EXPECT_THROW(ShutdownSignal second(ws), std::logic_error);
    EXPECT_FALSE(shutdown.requested());
    ASSERT_EQ(std::raise(SIGINT), 0);
    const auto r = ws.wait(kMatchTimeout);
    EXPECT_TRUE(r.woken);
    EXPECT_TRUE(shutdown.requested());
    EXPECT_EQ(shutdown.signal_number(), SIGINT);
  }
  ShutdownSignal again(ws);  // the previous one was uninstalled cleanly
  EXPECT_FALSE(again.requested());
}

TEST(DdsError, NamesTheCallAndCycloneReason) {
  try {
    check(DDS_RETCODE_BAD_PARAMETER, "dds_frobnicate(x)");
    FAIL() << "check() must throw on a negative code";
  } catch (const DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_EQ(std::string(e.what()), std::string("dds_frobnicate(x): ") + dds_strretcode(DDS_RETCODE_BAD_PARAMETER) +
                                         " (" + std::to_string(DDS_RETCODE_BAD_PARAMETER) + ")");
  }
  EXPECT_EQ(check(5, "dds_count"), 5);
}

TEST(DdsError, FailedCreateThrowsWithTopicName) {
  Participant participant(test_domain(), kInsecure);
  try {
    Topic<dive_VehicleState> bad(participant, "no spaces allowed!", reliable());
    FAIL() << "an invalid topic name must be rejected";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("dds_create_topic(no spaces allowed!)"), std::string::npos) << e.what();
  }
}

TEST(Qos, MakeQosRejectsInvalidProfiles) {
  QosProfile p;
  p.history_depth = 0;
  EXPECT_THROW((void)make_qos(p), std::invalid_argument);
  p = QosProfile{};
  p.deadline_s = -1.0;
  EXPECT_THROW((void)make_qos(p), std::invalid_argument);
  p = QosProfile{};
  p.history = History::KeepAll;
  p.history_depth = 0;  // ignored for keep_all
  EXPECT_NE(make_qos(p), nullptr);
}

TEST(Strings, SetStringFitsOrThrows) {
  char id[33];
  set_string(id, "sub-1");
  EXPECT_EQ(get_string(id), "sub-1");
  set_string(id, std::string(32, 'a'));
  EXPECT_EQ(get_string(id).size(), 32U);
  EXPECT_THROW(set_string(id, std::string(33, 'a')), std::length_error);
}

TEST(Strings, TruncatedNeverSplitsUtf8) {
  char small[5];                        // string<4>
  set_string_truncated(small, "ab\xC3\xA9z");  // "abéz" is 5 bytes
  EXPECT_EQ(get_string(small), "ab\xC3\xA9");
  set_string_truncated(small, "abc\xC3\xA9");  // é would straddle the limit: dropped whole
  EXPECT_EQ(get_string(small), "abc");
}

TEST(Strings, GetStringStopsAtArrayEndWithoutNul) {
  char raw[4] = {'a', 'b', 'c', 'd'};
  EXPECT_EQ(get_string(raw), "abcd");
}

}  // namespace
}  // namespace dive::dds::test
