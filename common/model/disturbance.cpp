#include "model/disturbance.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace dive::model {

std::string DisturbanceParams::validate() const {
  std::ostringstream err;
  if (!(std::isfinite(scale) && scale >= 0.0)) err << "scale must be >= 0";
  else if (!(force_std_per_scale >= 0.0 && std::isfinite(force_std_per_scale))) err << "force_std_per_scale must be >= 0";
  else if (!(moment_std_per_scale >= 0.0 && std::isfinite(moment_std_per_scale))) err << "moment_std_per_scale must be >= 0";
  else if (!(filter_pole_radps > 0.0 && std::isfinite(filter_pole_radps))) err << "filter_pole_radps must be > 0";
  else if (!(noise_sample_time_s > 0.0 && noise_sample_time_s <= 1.0)) err << "noise_sample_time_s must be in (0, 1]";
  return err.str();
}

FilteredNoise::FilteredNoise(double output_std, double pole_radps, double sample_time_s, std::uint64_t seed)
    : pole_radps_(pole_radps), sample_time_s_(sample_time_s), rng_(seed) {
  // Exact discretisation over one hold period T: y+ = a y + b u, a = e^{-pT}, b = (1 - a)/p.
  // Stationary variance b^2 var(u) / (1 - a^2) = output_std^2 fixes var(u).
  const double a = std::exp(-pole_radps * sample_time_s);
  const double b = (1.0 - a) / pole_radps;
  input_std_ = output_std * std::sqrt(1.0 - a * a) / b;
  held_input_ = input_std_ * normal_(rng_);
}

double FilteredNoise::advance(double dt_s) {
  // The step may span several hold periods (a 20 ms plant step over a 10 ms hold) or end inside one:
  // integrate exactly piece by piece, drawing a new sample at every hold boundary crossed, so the
  // output's statistics do not depend on the caller's step. (Drawing at most one sample per call held
  // each sample for the whole step and made the sea sqrt(dt/hold) too strong: 1.41x at 20 ms.)
  double left_s = dt_s;
  while (left_s > 0.0) {
    const double piece_s = std::min(left_s, sample_time_s_ - time_in_sample_s_);
    const double a = std::exp(-pole_radps_ * piece_s);
    output_ = a * output_ + (1.0 - a) / pole_radps_ * held_input_;
    time_in_sample_s_ += piece_s;
    left_s -= piece_s;
    // Small tolerance so that float round-off at a boundary does not leave a sliver of a sample.
    if (time_in_sample_s_ >= sample_time_s_ - 1e-12) {
      time_in_sample_s_ = 0.0;
      held_input_ = input_std_ * normal_(rng_);
      if (left_s < 1e-12) left_s = 0.0;
    }
  }
  return output_;
}

DisturbanceGenerator::DisturbanceGenerator(const DisturbanceParams& p)
    : enabled_(p.scale > 0.0),
      force_(p.scale * p.force_std_per_scale, p.filter_pole_radps, p.noise_sample_time_s, p.seed),
      // Distinct stream for the moment (the paper: "distinct disturbance force Zd and moment Md").
      moment_(p.scale * p.moment_std_per_scale, p.filter_pole_radps, p.noise_sample_time_s,
              p.seed * 6364136223846793005ULL + 1442695040888963407ULL) {}

Disturbance DisturbanceGenerator::next(double dt_s) {
  if (!enabled_) return {};
  const Disturbance now{force_.value(), moment_.value()};
  force_.advance(dt_s);
  moment_.advance(dt_s);
  return now;
}

}  // namespace dive::model
