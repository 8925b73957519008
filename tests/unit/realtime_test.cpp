// Real-time mode (node/realtime.hpp, issue 12): the refusal messages, the thread list, the page-fault
// counter, the services.yaml 'realtime' section, and that the mode changes the calling thread only.
#include "node/realtime.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <thread>

#include "config/config_error.hpp"
#include "node/service_config.hpp"

namespace dive::node {
namespace {

TEST(RealtimeRefusal, SchedulerNamesTheCapabilityAndTheComposeLines) {
  const auto m = realtime_refusal_message("dive-plant", RealtimeStep::LoopScheduler, EPERM, 80);
  EXPECT_NE(m.find("dive-plant: realtime mode refused"), std::string::npos) << m;
  EXPECT_NE(m.find("realtime mode needs CAP_SYS_NICE"), std::string::npos) << m;
  EXPECT_NE(m.find("cap_add SYS_NICE"), std::string::npos) << m;
  EXPECT_NE(m.find("ulimits rtprio 80"), std::string::npos) << m;
  EXPECT_NE(m.find("Operation not permitted"), std::string::npos) << m;  // strerror(EPERM)
}

TEST(RealtimeRefusal, LockingNamesIpcLockAndMemlock) {
  const auto m = realtime_refusal_message("dive-autopilot", RealtimeStep::LockMemory, ENOMEM, 0);
  EXPECT_NE(m.find("mlockall"), std::string::npos) << m;
  EXPECT_NE(m.find("CAP_IPC_LOCK"), std::string::npos) << m;
  EXPECT_NE(m.find("ulimits memlock -1"), std::string::npos) << m;
  EXPECT_NE(m.find("lock_memory: false"), std::string::npos) << m;
}

TEST(RealtimeThreads, OtherThreadIdsSkipsSelfAndNonNumbers) {
  EXPECT_EQ(other_thread_ids({"1", "42", "7", "x", "12a", "", "-3"}, 42), (std::vector<int>{1, 7}));
}

// AddressSanitizer keeps one shadow byte per 8 bytes of memory: each write also touches the shadow of the
// page, one fresh shadow page per 8 pages written (measured in the asan preset: 288 = 256 + 32 faults).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
constexpr std::size_t kBytesPerShadowByte = 8;

TEST(RealtimePageFaults, FirstTouchOfFreshPagesFaultsOncePerPage) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  constexpr std::size_t kPages = 256;
  constexpr std::size_t kSanitizerShadowPages = kAddressSanitizer ? kPages / kBytesPerShadowByte : 0;
  void* region = mmap(nullptr, kPages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(region, MAP_FAILED);
  const auto before = page_faults();
  for (std::size_t i = 0; i < kPages; ++i) static_cast<volatile char*>(region)[i * page] = 1;
  const auto first_touch = page_faults() - before;
  const auto again = page_faults();
  for (std::size_t i = 0; i < kPages; ++i) static_cast<volatile char*>(region)[i * page] = 2;
  const auto second_touch = page_faults() - again;
  munmap(region, kPages * page);
  // Transparent huge pages could map the range in fewer faults, never in more than one per page.
  EXPECT_GE(first_touch, 1u);
  EXPECT_LE(first_touch, kPages + kSanitizerShadowPages + 8);  // + the test's own stack/heap pages
  EXPECT_EQ(second_touch, 0u);         // a mapped page faults no more: what lock_memory buys the loop
}

TEST(RealtimeConfig, ShippedPrioritiesOrderPlantAboveWatchdogAboveAutopilot) {
  const auto c = load_service_config(DIVE_CONFIG_DIR);
  EXPECT_GT(c.realtime.plant.priority, c.realtime.watchdog.priority);
  EXPECT_GT(c.realtime.watchdog.priority, c.realtime.autopilot.priority);
  EXPECT_EQ(load_realtime_params(DIVE_CONFIG_DIR, "plant").priority, c.realtime.plant.priority);
  EXPECT_THROW(load_realtime_params(DIVE_CONFIG_DIR, "divectl"), std::invalid_argument);
}

std::string load_error(const std::string& yaml) {
  const auto dir = std::filesystem::temp_directory_path() / ("realtime_test." + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "services.yaml") << yaml;
  try {
    load_realtime_params(dir.string(), "plant");
  } catch (const config::ConfigError& e) {
    std::filesystem::remove_all(dir);
    return e.what();
  }
  std::filesystem::remove_all(dir);
  return "";
}

TEST(RealtimeConfig, BadValuesNameFileAndKey) {
  EXPECT_NE(load_error("realtime:\n  plant:\n    priority: 0\n").find("services.yaml: realtime.plant.priority"),
            std::string::npos);
  EXPECT_NE(load_error("realtime:\n  plant:\n    priority: 100\n").find("realtime.plant.priority"), std::string::npos);
  EXPECT_NE(load_error("realtime:\n  plant:\n    dds_threads_priority: -1\n").find("realtime.plant.dds_threads_priority"),
            std::string::npos);
  EXPECT_NE(load_error("realtime:\n  plant:\n    lock_memory: maybe\n").find("realtime.plant.lock_memory"),
            std::string::npos);
  EXPECT_NE(load_error("realtime:\n  plant:\n    prefault_stack_bytes: 1000000000\n")
                .find("realtime.plant.prefault_stack_bytes"),
            std::string::npos);
  EXPECT_NE(load_error("realtime:\n  plant:\n    priorty: 50\n").find("realtime.plant.priorty: unknown key"),
            std::string::npos);
  EXPECT_NE(load_error("realtime:\n  recorder: {}\n").find("realtime.recorder: unknown key"), std::string::npos);
  EXPECT_EQ(load_error("realtime:\n  plant:\n    priority: 99\n"), "");
}

// SCHED_FIFO is set for the calling thread only: the others (Cyclone's, here the test's main thread)
// keep their policy. Memory is not locked here (mlockall is process-wide). Needs CAP_SYS_NICE.
TEST(RealtimeEnter, WithoutDdsThreadsPriorityChangesTheCallingThreadOnly) {
  int policy_in_thread = -1, rc = -1;
  const int main_policy_before = sched_getscheduler(0);
  std::thread loop([&] {
    rc = enter_realtime(RealtimeParams{.priority = 10, .dds_threads_priority = 0, .lock_memory = false,
                                       .prefault_stack_bytes = 65536},
                        "test");
    policy_in_thread = sched_getscheduler(0);
  });
  loop.join();
  if (rc == kExitRealtimeRefused) GTEST_SKIP() << "no CAP_SYS_NICE here: refused as it must be";
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(policy_in_thread, SCHED_FIFO);
  EXPECT_EQ(sched_getscheduler(0), main_policy_before);
}

TEST(RealtimeEnter, DdsThreadsPriorityMovesTheProcessesOtherThreadsBelowTheLoop) {
  // The shipped setting (services.yaml realtime.*.dds_threads_priority 60): every other thread of the
  // process (here the test's main thread, standing in for Cyclone's) goes to SCHED_FIFO at that priority.
  int policy_in_thread = -1, rc = -1;
  std::thread loop([&] {
    rc = enter_realtime(RealtimeParams{.priority = 10, .dds_threads_priority = 5, .lock_memory = false,
                                       .prefault_stack_bytes = 65536},
                        "test");
    policy_in_thread = sched_getscheduler(0);
  });
  loop.join();
  if (rc == kExitRealtimeRefused) GTEST_SKIP() << "no CAP_SYS_NICE here: refused as it must be";
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(policy_in_thread, SCHED_FIFO);
  EXPECT_EQ(sched_getscheduler(0), SCHED_FIFO);
  sched_param param{};
  EXPECT_EQ(sched_getparam(0, &param), 0);
  EXPECT_EQ(param.sched_priority, 5);
  param.sched_priority = 0;
  EXPECT_EQ(sched_setscheduler(0, SCHED_OTHER, &param), 0);  // leave the test process as it was
}

}  // namespace
}  // namespace dive::node
