// Hold points of a lockstep plant (--hold-at-s): the soak runner's way to act at an exact step.
//
// The runner knows every command and fault of a profile in simulated time before the run. The plant
// gets those times; at each it stops after the state of that step has been answered (its planes for
// the next step are decided) and before integrating on, republishes the state every lockstep_resend_s
// (so the services stay fed and the watchdog sees a live plant), reports `holding` in its status, and
// waits until the runner has acted (sent the command and seen it acknowledged, killed or restarted a
// process and seen it settle) and sends SIGUSR1. Every event then lands on the same step in every run.
//
// HoldPoints is pure (steps in, verdict out); ReleaseSignal counts SIGUSR1s (the handler only
// increments an atomic: async-signal-safe) and the plant's loop, which wakes every resend period,
// reads the count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dive::plant {

class HoldPoints {
 public:
  HoldPoints() = default;
  // Each time t becomes the step round(t / dt_s). Throws std::invalid_argument for a negative or
  // non-finite time (the caller reports it as a usage error).
  HoldPoints(const std::vector<double>& times_s, double dt_s);

  // True when the plant must hold at `step` (a hold not yet released at this step).
  [[nodiscard]] bool holds_at(std::uint64_t step) const { return next_ < steps_.size() && steps_[next_] == step; }
  // The hold at the current step is released; the next one becomes due. Holds behind `step` (a step
  // the vehicle passed without holding, e.g. given twice) are dropped.
  void release(std::uint64_t step);
  [[nodiscard]] bool empty() const { return steps_.empty(); }
  [[nodiscard]] std::size_t remaining() const { return steps_.size() - next_; }
  [[nodiscard]] const std::vector<std::uint64_t>& steps() const { return steps_; }

 private:
  std::vector<std::uint64_t> steps_;  // sorted, unique
  std::size_t next_ = 0;
};

// SIGUSR1 counter. One per process; installs the handler on construction.
class ReleaseSignal {
 public:
  ReleaseSignal();
  [[nodiscard]] std::uint64_t count() const;
};

}  // namespace dive::plant
