#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace dive::sim {

MetricsAccumulator::MetricsAccumulator(double target_depth_ft, double settling_band_fraction,
                                       double divergence_pitch_deg)
    : target_ft_(target_depth_ft),
      band_ft_(settling_band_fraction * std::abs(target_depth_ft)),
      divergence_pitch_deg_(divergence_pitch_deg) {}

void MetricsAccumulator::add(double time_s, double depth_ft, double reference_ft, double pitch_deg,
                             double bow_deg, double stern_deg) {
  if (!(std::isfinite(depth_ft) && std::isfinite(pitch_deg) && std::isfinite(bow_deg) &&
        std::isfinite(stern_deg))) {
    m_.finite = false;
    diverged_ = true;
    return;
  }
  if (std::abs(depth_ft - target_ft_) > band_ft_) last_outside_s_ = time_s;
  m_.max_bow_deg = std::max(m_.max_bow_deg, std::abs(bow_deg));
  m_.max_stern_deg = std::max(m_.max_stern_deg, std::abs(stern_deg));
  m_.max_pitch_deg = std::max(m_.max_pitch_deg, std::abs(pitch_deg));
  m_.max_tracking_error_ft = std::max(m_.max_tracking_error_ft, std::abs(depth_ft - reference_ft));
  m_.final_depth_ft = depth_ft;
  if (std::abs(pitch_deg) > divergence_pitch_deg_) diverged_ = true;
}

ManoeuvreMetrics MetricsAccumulator::finish(double end_time_s, double hold_s) const {
  ManoeuvreMetrics out = m_;
  out.settling_time_s = last_outside_s_;
  out.converged = out.finite && !diverged_ && last_outside_s_ <= end_time_s - hold_s;
  return out;
}

}  // namespace dive::sim
