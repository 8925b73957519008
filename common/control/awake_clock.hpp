#pragma once
// The time a supervisor was actually running: wall time with every gap between two readings clipped to
// `max_step_s`. Pure: wall readings in, awake time out.
//
// Why: a deadline ("no autopilot status for 0.25 s") is a claim about the other process only if this
// one was running to receive. Measured in issue 9's CI: a watchdog stopped for 1.5 s (SIGSTOP; the same
// as a starved core) resumed, judged before its own receive thread had delivered the statuses queued in
// the socket, and declared "no autopilot status for 1.505 s" of an autopilot that never stopped. Ages
// measured on this clock count the watchdog's own stall as at most one step. The clip bounds the cost:
// on a machine that schedules the loop every g > max_step_s, a real deadline fires g / max_step_s later,
// never not at all.
#include <algorithm>
#include <cmath>
#include <limits>

namespace dive::control {

class AwakeClock {
 public:
  explicit AwakeClock(double max_step_s) : max_step_s_(max_step_s) {}

  // Feeds one wall-clock reading (any monotonic origin); returns the awake time after it. A reading
  // that goes back or is not finite advances nothing.
  double advance(double wall_s) {
    if (!std::isfinite(wall_s)) return awake_s_;
    if (has_last_ && wall_s > last_wall_s_) {
      if (wall_s - last_wall_s_ > max_step_s_) last_stall_at_s_ = awake_s_ + max_step_s_;
      awake_s_ += std::min(wall_s - last_wall_s_, max_step_s_);
    }
    if (!has_last_) first_wall_s_ = wall_s;
    if (!has_last_ || wall_s > last_wall_s_) last_wall_s_ = wall_s;
    has_last_ = true;
    return awake_s_;
  }
  [[nodiscard]] double now_s() const { return awake_s_; }
  // Awake time since the reading that ended the last stall; infinite if there was none. What this
  // process's own libraries judged on their timers just after a stall (Cyclone's liveliness leases
  // expired while nothing could be received) is suspect for a while: measured in issue 9, a 1.5 s
  // SIGSTOP made the autopilot's writers "not alive" for 5-14 ms on resume.
  [[nodiscard]] double since_last_stall_s() const {
    return awake_s_ - last_stall_at_s_;  // +inf before the first stall
  }
  // Wall time not counted: how long this process has been stalled in all.
  [[nodiscard]] double stalled_s() const { return has_last_ ? (last_wall_s_ - first_wall_s_) - awake_s_ : 0.0; }

 private:
  double max_step_s_;
  bool has_last_ = false;
  double first_wall_s_ = 0.0;
  double last_wall_s_ = 0.0;
  double awake_s_ = 0.0;
  // -inf until the first stall (not std::optional: GCC 12's -Wmaybe-uninitialized misfires on it under ASan).
  double last_stall_at_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace dive::control
