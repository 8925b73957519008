// Across processes, with the shipped QoS: when the autopilot's process dies or its control loop
// hangs, the plant's command reader accepts the always-writing backup within about one
// liveliness lease (0.5 s in config/qos.yaml), and never before the autopilot went quiet.
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <csignal>
#include <optional>
#include <string>
#include <vector>

extern char** environ;

namespace dive::dds::test {
namespace {

using Clock = std::chrono::steady_clock;

// The command_peer helper process; killed and reaped on destruction whatever happens.
class Peer {
 public:
  Peer(const std::string& topic, const char* mode) {
    const std::string domain = std::to_string(test_domain());
    std::vector<std::string> args{COMMAND_PEER_PATH, DIVE_CONFIG_DIR "/qos.yaml", domain, topic, mode};
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, COMMAND_PEER_PATH, nullptr, nullptr, argv.data(), environ) != 0) {
      pid_ = -1;
    }
  }
  ~Peer() { kill_now(); }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  [[nodiscard]] bool started() const { return pid_ > 0; }
  void kill_now() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_ = -1;
};

class CrossProcessFailover : public ::testing::Test {
 protected:
  void SetUp() override {
    profiles_ = load_qos_profiles(DIVE_CONFIG_DIR "/qos.yaml");
    topic_.emplace(participant_, topic_name("command"), find_profile(profiles_, "command"));
    // One reader of both partitions, as the recorder: Cyclone's ownership hand-over between the two.
    reader_.emplace(participant_, *topic_, find_profile(profiles_, "command_observer"));
    backup_.emplace(participant_, *topic_, find_profile(profiles_, "command_backup"));
  }

  // One backup control step: write, wait briefly for data, take what the plant would accept.
  std::vector<dive_HydroplaneCommand> backup_step() {
    dive_HydroplaneCommand cmd{};
    set_string(cmd.vehicle_id, "sub-1");
    set_string(cmd.source_id, "backup");
    cmd.seq = ++seq_;
    backup_->write(cmd);
    reader_->wait_for_data(20ms);
    return reader_->take();
  }

  // Runs backup steps until `stop(sample)` is true for an accepted sample; false on timeout.
  template <typename Stop>
  bool run_backup_until(Duration timeout, Stop stop) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      for (const auto& c : backup_step()) {
        if (stop(c)) {
          return true;
        }
      }
    }
    return false;
  }

  static bool from(const dive_HydroplaneCommand& c, const char* source) { return get_string(c.source_id) == source; }

  QosProfiles profiles_;
  Participant participant_{test_domain(), kInsecure};
  std::optional<Topic<dive_HydroplaneCommand>> topic_;
  std::optional<Reader<dive_HydroplaneCommand>> reader_;
  std::optional<Writer<dive_HydroplaneCommand>> backup_;
  std::uint64_t seq_ = 0;
};

TEST_F(CrossProcessFailover, BackupTakesOverWithinALeaseOfTheAutopilotBeingKilled) {
  Peer autopilot(topic_name("command"), "run");
  ASSERT_TRUE(autopilot.started());
  ASSERT_TRUE(run_backup_until(10s, [](const auto& c) { return from(c, "peer"); })) << "autopilot never owned the plant";
  // While the stronger autopilot writes, none of the backup's commands get through.
  EXPECT_FALSE(run_backup_until(300ms, [](const auto& c) { return from(c, "backup"); }));

  autopilot.kill_now();
  const auto killed = Clock::now();
  ASSERT_TRUE(run_backup_until(3s, [](const auto& c) { return from(c, "backup"); }));
  const double failover_s = std::chrono::duration<double>(Clock::now() - killed).count();
  RecordProperty("failover_after_sigkill_ms", static_cast<int>(failover_s * 1000));
  EXPECT_LT(failover_s, 1.5) << "lease is 0.5 s";
}

TEST_F(CrossProcessFailover, BackupTakesOverWhenTheAutopilotLoopHangs) {
  Peer autopilot(topic_name("command"), "hang");
  ASSERT_TRUE(autopilot.started());
  // The hung peer's last command carries bow_rad = 1; it stays alive and matched afterwards.
  ASSERT_TRUE(run_backup_until(10s, [](const auto& c) { return from(c, "peer") && c.bow_rad == 1.0; }));
  const auto last_write = Clock::now();
  ASSERT_TRUE(run_backup_until(3s, [](const auto& c) { return from(c, "backup"); }));
  const double failover_s = std::chrono::duration<double>(Clock::now() - last_write).count();
  RecordProperty("failover_after_hang_ms", static_cast<int>(failover_s * 1000));
  EXPECT_GT(failover_s, 0.3) << "ownership must not move before the 0.5 s lease runs out";
  EXPECT_LT(failover_s, 1.5);
  EXPECT_GT(reader_->liveliness_changed().not_alive_count, 0U);
}

}  // namespace
}  // namespace dive::dds::test
