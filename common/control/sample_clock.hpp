#pragma once
// The dt policy of a sampled controller: turns the sample times of the vehicle states it receives
// (the plant's simulated time) into integration steps. Pure: sample time in, verdict out.
//
// Why a class: the vehicle's time is not ours. A plant that restarts starts again from 0; a lockstep
// plant republishes a step until it is answered; a paused or lossy link leaves gaps. A controller that
// only compared against its last sample dropped every state of a restarted plant as "old" and flew
// blind (issue 9). Every consumer of vehicle time (autopilot, watchdog) uses this one policy:
//   first sample      -> First: initialise at this sample, no integration
//   dt in [min, max]  -> Step: integrate over dt
//   dt in (-back, min)-> Repeat: a republished (lockstep) or out-of-order sample: answer it with
//                        the held command, integrate nothing
//   dt > max          -> Gap: too long to integrate in one step (a paused link, dropped samples):
//                        the time is accepted, nothing is integrated over it (never loop a model
//                        over seconds of missed time); the caller decides what to re-initialise
//   dt <= -back, or `max_backward_samples` samples behind in a row -> Reset: vehicle time went
//                        backwards (a restarted plant): re-initialise as for the first sample
// `elapsed_s()` is a timeline that never goes backwards across resets: hold and recovery timers run on
// it, so a reset cannot freeze or fire them.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace dive::control {

struct SampleClockParams {
  double min_dt_s = 1e-4;        // below this a sample repeats the last one
  double max_dt_s = 0.2;         // above this it is a gap, not a step
  double reset_back_s = 0.2;     // vehicle time this far behind the last sample: the plant restarted
  // This many samples in a row behind the last one (not mere repeats of it) also mean a restart.
  std::uint32_t max_backward_samples = 10;

  [[nodiscard]] std::string validate() const {
    if (!(std::isfinite(min_dt_s) && min_dt_s > 0.0)) return "min_dt_s must be > 0";
    if (!(std::isfinite(max_dt_s) && max_dt_s > min_dt_s)) return "max_dt_s must be above min_dt_s";
    if (!(std::isfinite(reset_back_s) && reset_back_s > 0.0)) return "reset_back_s must be > 0";
    if (max_backward_samples < 1) return "max_backward_samples must be >= 1";
    return {};
  }
};

class SampleClock {
 public:
  enum class Verdict { First, Step, Repeat, Gap, Reset };
  struct Tick {
    Verdict verdict;
    double dt_s;              // the step to integrate (Step), else 0
    double previous_time_s;   // the last accepted sample time (NaN before the first)
  };

  explicit SampleClock(const SampleClockParams& p = {}) : p_(p) {}

  Tick observe(double sample_time_s) {
    const double previous = has_last_ ? last_s_ : std::nan("");
    if (!std::isfinite(sample_time_s)) return {Verdict::Repeat, 0.0, previous};  // never accepted as time
    if (!has_last_) return accept(Verdict::First, sample_time_s, 0.0, previous);
    const double dt = sample_time_s - last_s_;
    if (dt >= p_.min_dt_s && dt <= p_.max_dt_s) return accept(Verdict::Step, sample_time_s, dt, previous);
    if (dt > p_.max_dt_s) return accept(Verdict::Gap, sample_time_s, 0.0, previous);
    const bool behind = dt <= -p_.min_dt_s;
    if (dt <= -p_.reset_back_s || (behind && ++behind_ >= p_.max_backward_samples)) {
      ++resets_;
      return accept(Verdict::Reset, sample_time_s, 0.0, previous);
    }
    return {Verdict::Repeat, 0.0, previous};
  }

  // Forget the last sample: the next one is First (a controller re-initialised from outside).
  void forget() {
    has_last_ = false;
    behind_ = 0;
  }
  [[nodiscard]] std::optional<double> last_time_s() const {
    return has_last_ ? std::optional<double>(last_s_) : std::nullopt;
  }
  [[nodiscard]] double elapsed_s() const { return elapsed_s_; }
  [[nodiscard]] std::uint32_t resets() const { return resets_; }

 private:
  Tick accept(Verdict v, double t, double dt, double previous) {
    // A gap advances the timeline by its length (a paused link is time passing); a reset by nothing.
    if (v == Verdict::Step || v == Verdict::Gap) elapsed_s_ += t - last_s_;
    last_s_ = t;
    has_last_ = true;
    behind_ = 0;
    return {v, dt, previous};
  }

  SampleClockParams p_;
  double last_s_ = 0.0;  // valid while has_last_
  bool has_last_ = false;
  double elapsed_s_ = 0.0;
  std::uint32_t behind_ = 0, resets_ = 0;
};

inline const char* to_string(SampleClock::Verdict v) {
  switch (v) {
    case SampleClock::Verdict::First: return "first";
    case SampleClock::Verdict::Step: return "step";
    case SampleClock::Verdict::Repeat: return "repeat";
    case SampleClock::Verdict::Gap: return "gap";
    case SampleClock::Verdict::Reset: return "reset";
  }
  return "?";
}

}  // namespace dive::control
