#include "sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "model/units.hpp"
#include "model/world.hpp"

namespace dive::sim {

using model::kDegPerRad;

Eigen::Matrix2d design_input_matrix(const model::DivePlaneModel& plant, double au) {
  return au * control::input_matrix_in_controller_units(plant.input_matrix_rad());
}

control::DepthAutopilotParams depth_autopilot_params(const SimConfig& cfg, const control::SampleClockParams& clock) {
  return {cfg.autopilot, cfg.command, cfg.measurement_filter, clock, cfg.plant.speed_ftps};
}

namespace {
// The services' dt policy (services.yaml autopilot min_dt_s / max_dt_s), widened so that any fixed
// batch sample time is a Step: dive-sim --dt-s may lie outside the range a DDS link is judged by.
control::SampleClockParams batch_clock(double dt_s) {
  control::SampleClockParams p;
  p.min_dt_s = std::min(p.min_dt_s, 0.5 * dt_s);
  p.max_dt_s = std::max(p.max_dt_s, 2.0 * dt_s);
  p.reset_back_s = std::max(p.reset_back_s, 2.0 * dt_s);
  return p;
}
}  // namespace

SimResult run_scenario(const SimConfig& cfg, const std::function<void(const SimSample&)>& observer,
                       const MeasurementChannel& channel) {
  const auto& sc = cfg.scenario;
  model::World world({cfg.plant, cfg.disturbance, {}, {}, sc.initial_depth_ft});
  control::DepthAutopilot autopilot(depth_autopilot_params(cfg, batch_clock(sc.sample_time_s)),
                                    design_input_matrix(world.model(), sc.uncertainty_au));
  autopilot.set_target(sc.target_depth_ft, sc.max_depth_rate_ftps);
  MetricsAccumulator metrics(sc.target_depth_ft, sc.settling_band, sc.divergence_pitch_deg);

  const long steps = std::lround(sc.duration_s / sc.sample_time_s);
  const double dt = sc.sample_time_s;
  model::PlaneAngles command = world.applied();
  SimResult result;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    // A sample the sensor model drops is not answered: the planes keep the last command (as the plant).
    if (const auto measured = world.measure()) {
      const auto out = autopilot.update({channel ? channel(*measured) : *measured, t, world.applied()});
      command = out.command;
      const model::PlantState& s = world.state();
      metrics.add(t, s.depth_ft, out.reference_ft, s.pitch_rad * kDegPerRad, out.command_deg(0), out.command_deg(1));
      if (observer) observer(SimSample{t, s, out.reference_ft, out.command_deg, out.command, &autopilot.law_status()});
      if (metrics.diverged()) {
        result.steps = k + 1;
        result.metrics = metrics.finish(sc.duration_s, sc.settle_hold_s);
        return result;
      }
    }
    world.step(command, dt);
  }
  const model::PlantState& s = world.state();
  const auto& law = autopilot.law_status();
  metrics.add(sc.duration_s, s.depth_ft, autopilot.reference_ft(), s.pitch_rad * kDegPerRad, law.command_deg(0),
              law.command_deg(1));
  result.steps = steps;
  result.metrics = metrics.finish(sc.duration_s, sc.settle_hold_s);
  return result;
}

}  // namespace dive::sim
