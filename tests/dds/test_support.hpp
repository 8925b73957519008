// Shared helpers for the DDS layer tests.
#pragma once

#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "dds/waitset.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>

namespace dive::dds::test {

using namespace std::chrono_literals;

// gtest_discover_tests runs every test in its own process: a domain id from the pid keeps
// concurrently running tests (ctest -j) apart. Range 20..219 keeps Cyclone's ports valid.
inline dds_domainid_t test_domain() { return static_cast<dds_domainid_t>(20 + ::getpid() % 200); }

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
