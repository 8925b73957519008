#pragma once
// The sensor-noise soak profile (config/profiles/sensor-noise.yaml) flown in-process: model::World with
// the profile's sea, sensors and dropouts, one DepthAutopilot answering every delivered sample at 50 Hz,
// the profile's manoeuvre (20 m -> 29.144 m at 0 s, back at 300 s). No watchdog: the law flies it all.
#include <algorithm>
#include <cmath>

#include "control/depth_autopilot.hpp"
#include "model/units.hpp"
#include "model/world.hpp"
#include "sim/closed_loop.hpp"

namespace dive::test {

inline model::SensorParams sensor_noise_profile_sensors() {
  model::SensorParams s;
  s.depth_noise_std_ft = model::ft_from_m(0.05);
  s.pitch_noise_std_rad = model::rad_from_deg(0.05);
  s.heave_noise_std_ftps = model::ftps_from_mps(0.01);
  s.pitch_rate_noise_std_radps = model::rad_from_deg(0.02);
  s.dropout_probability = 0.005;
  s.dropout_max_samples = 5;
  s.seed = 32;
  return s;
}

struct NoisyFlight {
  double settled_error_m = 0.0;      // worst |measured depth - target| 200 s after each command (dive-soak's)
  double true_settled_error_m = 0.0; // the same of the true depth
  double max_pitch_deg = 0.0;
  double bow_rate_rms_degps = 0.0, stern_rate_rms_degps = 0.0;  // applied planes, as dive-soak reports them
  long dropped = 0;
};

inline NoisyFlight fly_sensor_noise_profile(const sim::SimConfig& cfg, double duration_s = 600.0,
                                            std::uint64_t sea_seed = 31, std::uint64_t sensor_seed = 32) {
  constexpr double kStepS = 0.02, kPeriodS = 600.0, kSettleAfterS = 200.0;
  const double start_m = 20.0, deep_m = 29.144;
  model::WorldParams wp{cfg.plant, cfg.disturbance, {}, sensor_noise_profile_sensors(), model::ft_from_m(start_m)};
  wp.disturbance.scale = 1.0;
  wp.disturbance.seed = sea_seed;
  wp.sensor.seed = sensor_seed;
  model::World world(wp);
  control::DepthAutopilot autopilot(sim::depth_autopilot_params(cfg, {}),
                                    sim::design_input_matrix(world.model(), cfg.scenario.uncertainty_au));
  NoisyFlight f;
  model::PlaneAngles command = world.applied(), previous = world.applied();
  double target_m = start_m, commanded_at_s = 0.0, bow_sq = 0.0, stern_sq = 0.0;
  const long steps = std::lround(duration_s / kStepS);
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * kStepS;
    const double phase = std::fmod(t, kPeriodS);
    const double wanted_m = phase < kPeriodS / 2 ? deep_m : start_m;
    if (k == 0 || wanted_m != target_m) {
      target_m = wanted_m;
      commanded_at_s = t;
      autopilot.set_target(model::ft_from_m(target_m), model::ft_from_m(0.25));  // services.yaml's rate limit
    }
    if (const auto measured = world.measure()) {
      command = autopilot.update({*measured, t, world.applied()}).command;
      if (t - commanded_at_s >= kSettleAfterS) {
        f.settled_error_m = std::max(f.settled_error_m, std::abs(model::m_from_ft(measured->depth_ft) - target_m));
        f.true_settled_error_m =
            std::max(f.true_settled_error_m, std::abs(model::m_from_ft(world.state().depth_ft) - target_m));
      }
    }
    f.max_pitch_deg = std::max(f.max_pitch_deg, std::abs(model::deg_from_rad(world.state().pitch_rad)));
    world.step(command, kStepS);
    const auto& now = world.applied();
    bow_sq += std::pow(model::deg_from_rad(now.bow_rad - previous.bow_rad) / kStepS, 2);
    stern_sq += std::pow(model::deg_from_rad(now.stern_rad - previous.stern_rad) / kStepS, 2);
    previous = now;
  }
  f.bow_rate_rms_degps = std::sqrt(bow_sq / static_cast<double>(steps));
  f.stern_rate_rms_degps = std::sqrt(stern_sq / static_cast<double>(steps));
  f.dropped = static_cast<long>(world.sensor_dropped());
  return f;
}

}  // namespace dive::test
