#pragma once
// A transport delay in whole plant steps: what goes in at step k comes out at step k + N, with
//   N = delay_steps(delay_s, dt_s) = ceil(delay_s / dt_s)
// i.e. a delay that is not a multiple of the step is rounded UP to whole steps (a transport delay is
// never shorter than configured; 1.5 steps acts as 2). A ratio within kWholeStepSlack of a whole count
// is that count, so 0.3 s at 1 ms is 300 steps although 0.3 / 0.001 is not exactly 300 in doubles.
// Until N values have gone in, out comes `initial`: the signal held it for all t < 0 (a vehicle at rest
// before the run starts). N follows each step's dt; at the fixed step dive-plant and dive-sim run it is
// one N for the whole run. N = 0 passes the input straight through (bit-identical to no delay line).
// Pure: no clock, explicit dt.
#include <cmath>
#include <cstddef>
#include <deque>

namespace dive::model {

inline constexpr double kWholeStepSlack = 1e-9;  // in steps

// Whole steps a delay of delay_s occupies at step dt_s (delay_s >= 0 finite, dt_s > 0: validated upstream).
[[nodiscard]] inline std::size_t delay_steps(double delay_s, double dt_s) {
  if (!(delay_s > 0.0) || !(dt_s > 0.0)) return 0;
  return static_cast<std::size_t>(std::ceil(delay_s / dt_s - kWholeStepSlack));
}

template <class T>
class TransportDelay {
 public:
  TransportDelay(double delay_s, const T& initial) : delay_s_(delay_s), initial_(initial) {}

  // This step's input in, the input of N steps ago out.
  T pass(const T& input, double dt_s) {
    const std::size_t n = delay_steps(delay_s_, dt_s);
    if (n == 0) return input;
    history_.push_back(input);
    while (history_.size() > n + 1) history_.pop_front();
    if (history_.size() == n + 1) filled_ = true;
    // Once full, a dt change that asks for more history than is kept gives the oldest value kept.
    return filled_ ? history_.front() : initial_;
  }
  [[nodiscard]] double delay_s() const { return delay_s_; }

 private:
  double delay_s_;
  T initial_;
  std::deque<T> history_;
  bool filled_ = false;
};

}  // namespace dive::model
