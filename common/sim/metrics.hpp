#pragma once
// Performance metrics of one depth manoeuvre, as the paper reports them (Ts, ucm, theta_m).
#include <limits>

namespace dive::sim {

struct ManoeuvreMetrics {
  double settling_time_s = 0.0;   // last time |h - h*| > band * |h*| (paper: 2 %)
  double max_bow_deg = 0.0;       // max |applied bow plane|
  double max_stern_deg = 0.0;     // max |applied stern plane|
  double max_pitch_deg = 0.0;     // max |theta|
  double final_depth_ft = 0.0;
  double max_tracking_error_ft = 0.0;  // max |h - h_r| against the command generator output
  bool finite = true;
  bool converged = false;
};

// Accumulates samples; pure, time passed in.
class MetricsAccumulator {
 public:
  MetricsAccumulator(double target_depth_ft, double settling_band_fraction, double divergence_pitch_deg);
  void add(double time_s, double depth_ft, double reference_ft, double pitch_deg, double bow_deg,
           double stern_deg);
  // converged: finite, never diverged, and inside the band for the last `hold_s` of the run.
  [[nodiscard]] ManoeuvreMetrics finish(double end_time_s, double hold_s) const;
  [[nodiscard]] bool diverged() const { return diverged_; }

 private:
  double target_ft_, band_ft_, divergence_pitch_deg_;
  ManoeuvreMetrics m_{};
  double last_outside_s_ = 0.0;
  bool diverged_ = false;
};

}  // namespace dive::sim
