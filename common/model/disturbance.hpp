#pragma once
// Random sea disturbance Zd(t), Md(t): band-limited white noise (a Gaussian sample held for
// `noise_sample_time_s`, as Simulink's block does) through 1/(s + pole), integrated exactly.
// Deterministic for a given seed; its statistics do not depend on the caller's step (a step
// spanning several hold periods draws one sample per period crossed).
#include <cstdint>
#include <random>
#include <string>

#include "model/dive_plane_model.hpp"

namespace dive::model {

struct DisturbanceParams {
  double scale = 0.0;                  // 0 = off, 1 = paper's Case 2 level, 5x, 10x (Table 5)
  double force_std_per_scale = 3000.0;   // stationary std of filtered Zd at scale 1, slug ft/s^2
  double moment_std_per_scale = 3000.0;  // stationary std of filtered Md at scale 1, slug ft^2/s^2
  double filter_pole_radps = 5.0;      // the paper's 1/(s+5)
  double noise_sample_time_s = 0.01;   // hold time of each white-noise sample
  std::uint64_t seed = 1;

  [[nodiscard]] std::string validate() const;
};

class FilteredNoise {
 public:
  FilteredNoise(double output_std, double pole_radps, double sample_time_s, std::uint64_t seed);
  // Advances by dt_s and returns the filter output at the end of the step.
  double advance(double dt_s);
  [[nodiscard]] double value() const { return output_; }

 private:
  double input_std_;  // std of the held white-noise samples giving the requested output std
  double pole_radps_, sample_time_s_;
  double time_in_sample_s_ = 0.0;
  double held_input_ = 0.0;
  double output_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

class DisturbanceGenerator {
 public:
  explicit DisturbanceGenerator(const DisturbanceParams& p);
  // Disturbance to apply over the next step of dt_s (the value at the start of the step).
  Disturbance next(double dt_s);

 private:
  bool enabled_;
  FilteredNoise force_, moment_;
};

}  // namespace dive::model
