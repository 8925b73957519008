#include "model/environment.hpp"

#include <cmath>

namespace dive::model {

Disturbance GustSchedule::at(double sim_time_s) const {
  Disturbance sum;
  for (const auto& g : steps_) {
    if (sim_time_s >= g.start_s && sim_time_s < g.start_s + g.duration_s) {
      sum.force_z += g.force_z;
      sum.moment_m += g.moment_m;
    }
  }
  return sum;
}

std::string SensorParams::validate() const {
  for (const double s : {depth_noise_std_ft, pitch_noise_std_rad, heave_noise_std_ftps, pitch_rate_noise_std_radps}) {
    if (!(std::isfinite(s) && s >= 0.0)) return "noise standard deviations must be finite and >= 0";
  }
  if (!(dropout_probability >= 0.0 && dropout_probability < 1.0)) return "dropout_probability must be in [0, 1)";
  if (dropout_max_samples < 1) return "dropout_max_samples must be >= 1";
  return {};
}

SensorChannel::SensorChannel(const SensorParams& p) : p_(p), rng_(p.seed) {}

double SensorChannel::noisy(double value, double std_dev) {
  return std_dev > 0.0 ? value + std_dev * normal_(rng_) : value;
}

std::optional<PlantState> SensorChannel::measure(const PlantState& truth) {
  if (dropout_left_ > 0) {
    --dropout_left_;
    ++dropped_;
    return std::nullopt;
  }
  const PlantState measured{noisy(truth.heave_ftps, p_.heave_noise_std_ftps),
                            noisy(truth.pitch_rad, p_.pitch_noise_std_rad),
                            noisy(truth.pitch_rate_radps, p_.pitch_rate_noise_std_radps),
                            noisy(truth.depth_ft, p_.depth_noise_std_ft)};
  // A delivered sample may be followed by a dropout of 1..max samples (never two back to back).
  if (p_.dropout_probability > 0.0 && uniform_(rng_) < p_.dropout_probability) {
    dropout_left_ = 1 + static_cast<std::uint32_t>(uniform_(rng_) * p_.dropout_max_samples) % p_.dropout_max_samples;
  }
  return measured;
}

}  // namespace dive::model
