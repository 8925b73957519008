// SIGINT/SIGTERM -> WaitSet::wake(), for a clean exit from a service's wait loop.
#pragma once

#include "dds/waitset.hpp"

#include <thread>

namespace dive::dds {

// While alive, SIGINT and SIGTERM wake `waitset` (its WaitResult::woken becomes true) instead
// of killing the process; a second signal gets the default action (so a hung service still
// dies on a second Ctrl-C). The handler itself only posts a semaphore (async-signal-safe); a
// helper thread does the DDS call. One instance per process; declare it after the WaitSet.
class ShutdownSignal {
 public:
  explicit ShutdownSignal(WaitSet& waitset);
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  [[nodiscard]] bool requested() const noexcept;
  [[nodiscard]] int signal_number() const noexcept;  // 0 until a signal arrived

 private:
  std::thread watcher_;
};

}  // namespace dive::dds
