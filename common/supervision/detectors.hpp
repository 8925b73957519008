#pragma once
// Building blocks of the fault detectors: time is passed in (seconds, monotonic), nothing else.
#include <cmath>
#include <limits>

namespace dive::supervision {

// A condition that must hold for `trip_hold_s` to trip, and be absent for `clear_hold_s` to clear.
class HoldDetector {
 public:
  HoldDetector(double trip_hold_s = 0.0, double clear_hold_s = 0.0) : trip_hold_s_(trip_hold_s), clear_hold_s_(clear_hold_s) {}

  bool update(double now_s, bool condition) {
    if (condition) {
      if (!std::isfinite(since_true_s_)) since_true_s_ = now_s;
      since_false_s_ = kNever;
      if (now_s - since_true_s_ >= trip_hold_s_) active_ = true;
    } else {
      if (!std::isfinite(since_false_s_)) since_false_s_ = now_s;
      since_true_s_ = kNever;
      if (now_s - since_false_s_ >= clear_hold_s_) active_ = false;
    }
    return active_;
  }
  [[nodiscard]] bool active() const { return active_; }
  void reset() { *this = HoldDetector(trip_hold_s_, clear_hold_s_); }

 private:
  static constexpr double kNever = std::numeric_limits<double>::quiet_NaN();
  double trip_hold_s_, clear_hold_s_;
  double since_true_s_ = kNever, since_false_s_ = kNever;
  bool active_ = false;
};

// |value| above `trip` (for trip_hold_s) trips; it clears only once |value| is below `clear` < trip
// (for clear_hold_s): hysteresis in value and in time, so a signal hovering at the bound cannot flap.
class ThresholdDetector {
 public:
  ThresholdDetector(double trip, double clear, double trip_hold_s, double clear_hold_s)
      : trip_(trip), clear_(clear), hold_(trip_hold_s, clear_hold_s) {}

  bool update(double now_s, double value) {
    const double v = std::abs(value);
    const bool over = !std::isfinite(v) || v > trip_;
    const bool under = std::isfinite(v) && v < clear_;
    // Between clear and trip the previous verdict stands.
    return hold_.update(now_s, over || (hold_.active() && !under));
  }
  [[nodiscard]] bool active() const { return hold_.active(); }
  void reset() { hold_.reset(); }

 private:
  double trip_, clear_;
  HoldDetector hold_;
};

}  // namespace dive::supervision
