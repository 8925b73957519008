#pragma once
// Scripted environment for soak profiles, on top of the random sea of disturbance.hpp:
//  - GustSchedule: step gusts (a force and a moment held for a while), e.g. a wave slam or a
//    density front, the case the adaptive law must absorb without the watchdog stepping in;
//  - SensorChannel: what the vehicle's sensors report of the true state: Gaussian noise on each
//    measured quantity and dropped samples (bursts), which the autopilot must ride through.
// Pure and deterministic for a seed: state in, measurement out, explicit time.
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "model/dive_plane_model.hpp"

namespace dive::model {

struct GustStep {
  double start_s = 0.0;     // simulated time the gust begins
  double duration_s = 0.0;  // it is held for this long, then gone
  double force_z = 0.0;     // added to Zd, slug ft/s^2
  double moment_m = 0.0;    // added to Md, slug ft^2/s^2
};

class GustSchedule {
 public:
  GustSchedule() = default;
  explicit GustSchedule(std::vector<GustStep> steps) : steps_(std::move(steps)) {}
  // Sum of the gusts active at sim_time_s (start inclusive, end exclusive).
  [[nodiscard]] Disturbance at(double sim_time_s) const;
  [[nodiscard]] bool empty() const { return steps_.empty(); }

 private:
  std::vector<GustStep> steps_;
};

struct SensorParams {
  double depth_noise_std_ft = 0.0;
  double pitch_noise_std_rad = 0.0;
  double heave_noise_std_ftps = 0.0;
  double pitch_rate_noise_std_radps = 0.0;
  double dropout_probability = 0.0;  // chance that a delivered sample is followed by a dropout
  std::uint32_t dropout_max_samples = 1;  // a dropout loses 1..max consecutive samples (uniform)
  std::uint64_t seed = 1;

  [[nodiscard]] std::string validate() const;  // empty when valid
};

class SensorChannel {
 public:
  explicit SensorChannel(const SensorParams& p);
  // The measurement of `truth` for this sample, or nullopt when the sample is lost.
  [[nodiscard]] std::optional<PlantState> measure(const PlantState& truth);
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }

 private:
  double noisy(double value, double std_dev);
  SensorParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint32_t dropout_left_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace dive::model
