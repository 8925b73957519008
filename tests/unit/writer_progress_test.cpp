// node::WriterProgress (node/writer_progress.hpp): seq and step move forward per (writer, vehicle), and a
// restarted writer -- a new DDS writer, so a new key -- starts again.
#include "node/writer_progress.hpp"

#include <gtest/gtest.h>

namespace dive::node {
namespace {

constexpr std::uint64_t kPlant = 0x101, kRestartedPlant = 0x202;  // publication handles
constexpr std::uint64_t kSub1 = 7, kSub2 = 8;                      // instance handles (vehicles)

TEST(WriterProgress, InOrderAndGapsAccepted) {
  WriterProgress p;
  EXPECT_EQ(p.check(kPlant, kSub1, 1, 0), "");
  EXPECT_EQ(p.check(kPlant, kSub1, 2, 1), "");
  EXPECT_EQ(p.check(kPlant, kSub1, 9, 8), "");  // samples lost in between: a gap, not a refusal
  EXPECT_EQ(p.refused(), 0u);
}

TEST(WriterProgress, RepeatedOrOlderSeqRefused) {
  WriterProgress p;
  ASSERT_EQ(p.check(kPlant, kSub1, 5), "");
  EXPECT_NE(p.check(kPlant, kSub1, 5).find("seq 5 not above the writer's last 5"), std::string::npos);
  EXPECT_NE(p.check(kPlant, kSub1, 4), "");
  EXPECT_EQ(p.refused(), 2u);
  EXPECT_EQ(p.check(kPlant, kSub1, 6), "");  // a refused sample left the last at 5
}

TEST(WriterProgress, StepMovingBackwardsRefusedRepeatAccepted) {
  WriterProgress p;
  ASSERT_EQ(p.check(kPlant, kSub1, 100, 500), "");
  // A lockstep republish: the same step with a new seq.
  EXPECT_EQ(p.check(kPlant, kSub1, 101, 500), "");
  // The same writer, a new seq, but step 499 after 500: the plant's step never goes back.
  const auto why = p.check(kPlant, kSub1, 102, 499);
  EXPECT_NE(why.find("step 499 before the writer's last 500"), std::string::npos) << why;
  EXPECT_EQ(p.refused(), 1u);
  EXPECT_EQ(p.check(kPlant, kSub1, 103, 501), "");
}

TEST(WriterProgress, RestartedWriterStartsAgain) {
  WriterProgress p;
  ASSERT_EQ(p.check(kPlant, kSub1, 3000, 2999), "");
  // The plant restarted: a new writer whose seq and step start at the beginning (the time reset is the
  // consumers' TIME_RESET, not a refusal).
  EXPECT_EQ(p.check(kRestartedPlant, kSub1, 1, 0), "");
  EXPECT_EQ(p.check(kRestartedPlant, kSub1, 2, 1), "");
  EXPECT_EQ(p.refused(), 0u);
  EXPECT_EQ(p.writers(), 2u);
}

TEST(WriterProgress, EachVehicleOfAWriterHasItsOwnSequence) {
  WriterProgress p;  // one fleet plant, one writer, its vehicles numbered apart
  ASSERT_EQ(p.check(kPlant, kSub1, 40), "");
  EXPECT_EQ(p.check(kPlant, kSub2, 1), "");
  EXPECT_EQ(p.check(kPlant, kSub1, 41), "");
  EXPECT_NE(p.check(kPlant, kSub2, 1), "");
}

TEST(WriterProgress, StepNotJudgedWhereNotGiven) {
  WriterProgress p;  // commands and autopilot statuses echo the plant's step: seq only
  ASSERT_EQ(p.check(kPlant, kSub1, 1, 800), "");
  EXPECT_EQ(p.check(kPlant, kSub1, 2), "");
  EXPECT_EQ(p.check(kPlant, kSub1, 3, 801), "");
}

TEST(WriterProgress, BoundedByForgettingTheLeastRecent) {
  WriterProgress p(2);
  ASSERT_EQ(p.check(1, kSub1, 10), "");
  ASSERT_EQ(p.check(2, kSub1, 10), "");
  ASSERT_EQ(p.check(1, kSub1, 11), "");  // writer 2 is now the least recently accepted
  ASSERT_EQ(p.check(3, kSub1, 10), "");  // at the bound: writer 2 is forgotten
  EXPECT_EQ(p.writers(), 2u);
  EXPECT_NE(p.check(1, kSub1, 11), "");  // writer 1 is still remembered
  EXPECT_EQ(p.check(2, kSub1, 10), "");  // writer 2 starts again
}

}  // namespace
}  // namespace dive::node
