#include "sim/closed_loop.hpp"

#include <cmath>

#include "model/plane_actuator.hpp"
#include "model/units.hpp"

namespace dive::sim {

using model::kDegPerRad;

control::Vector4 controller_state(const model::PlantState& s, double speed_ftps) {
  const double depth_rate = s.heave_ftps * std::cos(s.pitch_rad) - speed_ftps * std::sin(s.pitch_rad);
  return {s.depth_ft, s.pitch_rad * kDegPerRad, depth_rate, s.pitch_rate_radps * kDegPerRad};
}

Eigen::Matrix2d design_input_matrix(const model::DivePlaneModel& plant, double au) {
  return au * control::input_matrix_in_controller_units(plant.input_matrix_rad());
}

SimResult run_scenario(const SimConfig& cfg, const std::function<void(const SimSample&)>& observer) {
  const model::DivePlaneModel plant(cfg.plant);
  model::DisturbanceGenerator disturbance(cfg.disturbance);
  control::CommandGenerator command(cfg.command);
  control::L1Autopilot autopilot(cfg.autopilot, design_input_matrix(plant, cfg.scenario.uncertainty_au));
  const auto& sc = cfg.scenario;
  MetricsAccumulator metrics(sc.target_depth_ft, sc.settling_band, sc.divergence_pitch_deg);

  model::PlantState state{};
  state.depth_ft = sc.initial_depth_ft;
  model::PlaneActuator actuator(cfg.plant.plane_limit_deg / kDegPerRad, cfg.plant.plane_rate_limit_degps / kDegPerRad);
  autopilot.reset(controller_state(state, cfg.plant.speed_ftps));
  command.reset(state.depth_ft);
  const long steps = std::lround(sc.duration_s / sc.sample_time_s);
  const double dt = sc.sample_time_s;
  SimResult result;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const control::Vector4 x = controller_state(state, cfg.plant.speed_ftps);
    const double reference_ft = command.reference();
    const control::Vector2 u_deg = autopilot.update(x, control::Vector2(reference_ft, 0.0), dt);
    metrics.add(t, state.depth_ft, reference_ft, x(1), u_deg(0), u_deg(1));
    if (observer) observer(SimSample{t, state, reference_ft, u_deg, &autopilot.status()});
    if (metrics.diverged()) {
      result.steps = k + 1;
      result.metrics = metrics.finish(sc.duration_s, sc.settle_hold_s);
      return result;
    }
    const model::PlaneAngles planes = actuator.apply({u_deg(0) / kDegPerRad, u_deg(1) / kDegPerRad}, dt);
    state = plant.step_rk4(state, planes, disturbance.next(dt), dt);
    command.step(sc.target_depth_ft, dt);
  }
  const control::Vector4 x = controller_state(state, cfg.plant.speed_ftps);
  metrics.add(sc.duration_s, state.depth_ft, command.reference(), x(1), autopilot.status().command_deg(0),
              autopilot.status().command_deg(1));
  result.steps = steps;
  result.metrics = metrics.finish(sc.duration_s, sc.settle_hold_s);
  return result;
}

}  // namespace dive::sim
