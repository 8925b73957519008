// Shared helpers for the DDS layer tests.
#pragma once

#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "dds/waitset.hpp"
#include "test_insecure.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#include <chrono>
#include <string>

namespace dive::dds::test {

using namespace std::chrono_literals;

// gtest_discover_tests runs every test in its own process. Each process locks a domain id in the
// directory tools/dds_domain.py uses (flock, released by the kernel when the process exits), so
// concurrently running tests, soaks and benchmarks never share a domain. 1..230 keeps Cyclone's
// port mapping below 65536.
inline dds_domainid_t test_domain() {
  static const dds_domainid_t claimed = [] {
    const char* dir_env = std::getenv("DIVE_DOMAIN_LOCK_DIR");
    const std::string dir = dir_env != nullptr ? dir_env : "/tmp/dive-dds-domains";
    ::mkdir(dir.c_str(), 0777);  // EEXIST is fine; a real failure shows up as open() failing below
    constexpr int first_id = 1, span = 230;
    for (int i = 0; i < span; ++i) {
      const int id = first_id + (::getpid() + i) % span;
      const int fd = ::open((dir + "/" + std::to_string(id) + ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return static_cast<dds_domainid_t>(id);  // fd kept open: lock held
      ::close(fd);
    }
    ADD_FAILURE() << "no free DDS domain id in " << dir;
    return static_cast<dds_domainid_t>(first_id + ::getpid() % span);
  }();
  return claimed;
}

// A topic name unique to the running test, so leftovers of one test never match another.
inline std::string topic_name(const std::string& what) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string("test/") + info->test_suite_name() + "/" + info->name() + "/" + what;
}

// A reliable keep-last profile for tests that only change a few fields.
inline QosProfile reliable(std::int32_t depth = 8) {
  QosProfile p;
  p.reliability = Reliability::Reliable;
  p.history = History::KeepLast;
  p.history_depth = depth;
  return p;
}

// Re-evaluates `done` each time `ws` triggers (or every 50 ms) until it holds or `timeout`
// passes. Synchronises on DDS conditions, never on a fixed sleep.
template <typename Pred>
bool wait_until(WaitSet& ws, Duration timeout, Pred done) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= Duration::zero()) {
      return false;
    }
    ws.wait(std::min<Duration>(std::chrono::duration_cast<Duration>(left), 50ms));
  }
  return true;
}

inline constexpr Duration kMatchTimeout = 5s;

}  // namespace dive::dds::test
