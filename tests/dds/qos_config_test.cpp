// QoS profiles from YAML: the shipped config and every way a value can be wrong.
#include "dds/qos_config.hpp"

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

namespace dive::dds {
namespace {

const char* const kProfileNames[] = {"state",     "command",          "command_backup",   "command_override",
                                     "reference", "autopilot_status", "supervisor_event", "operator_request",
                                     "plant_status"};

TEST(QosConfig, ShippedFileHasEveryTopicProfile) {
  const QosProfiles profiles = load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
  for (const char* name : kProfileNames) {
    EXPECT_EQ(profiles.count(name), 1U) << name;
  }
  const QosProfile& state = profiles.at("state");
  EXPECT_EQ(state.reliability, Reliability::Reliable);
  EXPECT_EQ(state.durability, Durability::Volatile);
  EXPECT_GT(state.deadline_s, 0.1) << "must exceed the 10 Hz period";

  const QosProfile& cmd = profiles.at("command");
  EXPECT_EQ(cmd.ownership, Ownership::Exclusive);
  EXPECT_EQ(cmd.ownership_strength, 20);
  EXPECT_EQ(cmd.liveliness, Liveliness::ManualByTopic);
  EXPECT_DOUBLE_EQ(cmd.lease_s, 0.5);

  // base: command -> identical except for the strength, so readers and writers always match.
  for (const auto& [name, strength] : {std::pair{"command_backup", 10}, std::pair{"command_override", 30}}) {
    QosProfile p = profiles.at(name);
    EXPECT_EQ(p.ownership_strength, strength) << name;
    p.ownership_strength = cmd.ownership_strength;
    EXPECT_EQ(p.deadline_s, cmd.deadline_s);
    EXPECT_EQ(p.lease_s, cmd.lease_s);
    EXPECT_EQ(p.liveliness, cmd.liveliness);
    EXPECT_EQ(p.ownership, cmd.ownership);
    EXPECT_EQ(p.history_depth, cmd.history_depth);
  }
  EXPECT_EQ(profiles.at("reference").durability, Durability::TransientLocal);
  EXPECT_EQ(profiles.at("reference").history_depth, 1);
  EXPECT_EQ(profiles.at("supervisor_event").durability, Durability::TransientLocal);
  EXPECT_EQ(profiles.at("operator_request").history, History::KeepAll);
}

TEST(QosConfig, KeysAreOptionalAndDefaultToQosProfile) {
  const auto profiles = parse_qos_profiles("profiles:\n  p: {}\n");
  const QosProfile& p = profiles.at("p");
  const QosProfile d;
  EXPECT_EQ(p.reliability, d.reliability);
  EXPECT_EQ(p.history_depth, d.history_depth);
  EXPECT_EQ(p.deadline_s, 0.0);
}

TEST(QosConfig, FindProfileListsKnownNames) {
  const auto profiles = parse_qos_profiles("profiles:\n  a: {}\n  b: {}\n");
  try {
    (void)find_profile(profiles, "c");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'c'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("a, b"), std::string::npos) << e.what();
  }
}

struct BadCase {
  const char* name;
  const char* yaml;
  std::vector<const char*> message_parts;  // all must appear in the error
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class QosConfigRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(QosConfigRejects, WithMessageNamingKeyAndAllowedValues) {
  const BadCase& c = GetParam();
  try {
    (void)parse_qos_profiles(c.yaml, "test.yaml");
    FAIL() << "accepted: " << c.yaml;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("test.yaml", 0), 0U) << msg;
    for (const char* part : c.message_parts) {
      EXPECT_NE(msg.find(part), std::string::npos) << "missing '" << part << "' in: " << msg;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    QosConfig, QosConfigRejects,
    ::testing::Values(
        BadCase{"UnknownReliability", "profiles:\n  state:\n    reliability: sometimes\n",
                {"profiles.state.reliability", "'sometimes'", "reliable, best_effort"}},
        BadCase{"UnknownDurability", "profiles:\n  s:\n    durability: persistent\n",
                {"profiles.s.durability", "volatile, transient_local"}},
        BadCase{"UnknownLiveliness", "profiles:\n  s:\n    liveliness: manual\n",
                {"profiles.s.liveliness", "automatic, manual_by_participant, manual_by_topic"}},
        BadCase{"UnknownOwnership", "profiles:\n  s:\n    ownership: mine\n", {"profiles.s.ownership", "shared, exclusive"}},
        BadCase{"UnknownHistory", "profiles:\n  s:\n    history: keep_some\n", {"profiles.s.history", "keep_last, keep_all"}},
        BadCase{"NegativeDeadline", "profiles:\n  command:\n    deadline_s: -0.1\n",
                {"profiles.command.deadline_s", "[0, 3600]", "-0.1"}},
        BadCase{"InfiniteLease", "profiles:\n  s:\n    lease_s: .inf\n", {"profiles.s.lease_s", "[0, 3600]"}},
        BadCase{"NonNumericDeadline", "profiles:\n  s:\n    deadline_s: soon\n", {"profiles.s.deadline_s", "'soon'"}},
        BadCase{"BlockingTooLong", "profiles:\n  s:\n    max_blocking_s: 61\n", {"profiles.s.max_blocking_s", "[0, 60]"}},
        BadCase{"ZeroDepth", "profiles:\n  s:\n    depth: 0\n", {"profiles.s.depth", "[1, 100000]"}},
        BadCase{"FractionalDepth", "profiles:\n  s:\n    depth: 4.5\n", {"profiles.s.depth", "integer", "'4.5'"}},
        BadCase{"NegativeStrength", "profiles:\n  s:\n    strength: -1\n", {"profiles.s.strength", "[0, 2147483647]"}},
        BadCase{"UnknownKey", "profiles:\n  s:\n    deadline: 0.1\n", {"profiles.s.deadline", "unknown key", "deadline_s"}},
        BadCase{"ListValue", "profiles:\n  s:\n    reliability: [reliable]\n", {"profiles.s.reliability", "scalar"}},
        BadCase{"ProfileNotAMap", "profiles:\n  s: reliable\n", {"profiles.s", "mapping"}},
        BadCase{"MissingBase", "profiles:\n  s:\n    base: nope\n", {"profiles.s.base", "'nope'"}},
        BadCase{"BaseLoop", "profiles:\n  a:\n    base: b\n  b:\n    base: a\n", {".base", "loops"}},
        BadCase{"NoProfilesKey", "state:\n  reliability: reliable\n", {"state", "unknown key", "profiles"}},
        BadCase{"EmptyDocument", "", {"profiles"}},
        BadCase{"SyntaxError", "profiles:\n  s: {reliability: reliable\n", {"test.yaml"}},
        BadCase{"LineNumberReported", "profiles:\n  s:\n    history: keep_last\n    depth: -3\n", {"test.yaml: profiles.s.depth: -3", "[line 4]"}}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return std::string(info.param.name); });

TEST(QosConfig, MissingFileNamesThePath) {
  try {
    (void)load_qos_profiles("/nonexistent/qos.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/qos.yaml"), std::string::npos) << e.what();
  }
}

TEST(QosConfig, BaseIsResolvedWhateverTheOrder) {
  const auto profiles = parse_qos_profiles(
      "profiles:\n"
      "  child:\n    base: parent\n    strength: 5\n"
      "  parent:\n    ownership: exclusive\n    deadline_s: 0.3\n    strength: 9\n");
  EXPECT_EQ(profiles.at("child").ownership, Ownership::Exclusive);
  EXPECT_DOUBLE_EQ(profiles.at("child").deadline_s, 0.3);
  EXPECT_EQ(profiles.at("child").ownership_strength, 5);
  EXPECT_EQ(profiles.at("parent").ownership_strength, 9);
}

}  // namespace
}  // namespace dive::dds
