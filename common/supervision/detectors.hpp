#pragma once
// Building blocks of the fault detectors: time is passed in (seconds, monotonic), nothing else.
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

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

// Is the vehicle closing on the reference-model response? Fed |h - h_model| every update; reports a
// loss of progress when the error is at least floor_m AND it has not shrunk over the last window_s
// (the error now is not below the error window_s ago). Saturated planes or estimates at their
// projection bounds are normal in hard manoeuvres (paper Table 2; sigma at its bound for a whole
// soak); only together with a loss of progress do they mean the law has run out of authority or
// adaptation. Until window_s of history exists there is no verdict (no loss of progress).
class ProgressMonitor {
 public:
  ProgressMonitor(double floor_m, double window_s) : floor_m_(floor_m), window_s_(window_s) {}

  bool update(double now_s, double error_m) {
    const double e = std::abs(error_m);
    if (!std::isfinite(e)) return lost_ = true;
    // Keep samples no closer than 1/kSamplesPerWindow of the window: bounded memory at any update rate.
    if (!history_.empty() && now_s < history_.back().first) history_.clear();  // time went backwards: a new run
    if (history_.empty() || now_s - history_.back().first >= window_s_ / kSamplesPerWindow) history_.emplace_back(now_s, e);
    // The oldest sample at most window_s old is the reference; drop the ones before it.
    while (history_.size() > 1 && now_s - history_[1].first >= window_s_) history_.pop_front();
    const bool full = now_s - history_.front().first >= window_s_;
    then_m_ = history_.front().second;
    lost_ = full && e >= floor_m_ && e >= then_m_;
    return lost_;
  }
  [[nodiscard]] bool lost() const { return lost_; }
  // |error| window_s ago (the comparison value), for diagnostics.
  [[nodiscard]] double error_then_m() const { return then_m_; }
  void reset() { *this = ProgressMonitor(floor_m_, window_s_); }

 private:
  static constexpr double kSamplesPerWindow = 50.0;
  double floor_m_, window_s_;
  std::deque<std::pair<double, double>> history_;
  double then_m_ = 0.0;
  bool lost_ = false;
};

// First-order low-pass with the time constant in seconds, time passed in; tau 0 = pass-through.
class LowPass {
 public:
  explicit LowPass(double tau_s = 0.0) : tau_s_(tau_s) {}
  double update(double now_s, double value) {
    if (!std::isfinite(last_s_) || tau_s_ <= 0.0 || !std::isfinite(y_) || !std::isfinite(value)) {
      y_ = value;
    } else if (now_s > last_s_) {
      const double a = 1.0 - std::exp(-(now_s - last_s_) / tau_s_);
      y_ += a * (value - y_);
    }
    last_s_ = now_s;
    return y_;
  }
  [[nodiscard]] double value() const { return y_; }
  void reset(double value) {
    y_ = value;
    last_s_ = std::numeric_limits<double>::quiet_NaN();
  }

 private:
  double tau_s_;
  double y_ = 0.0, last_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace dive::supervision
