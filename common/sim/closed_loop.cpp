#include "sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "model/units.hpp"
#include "model/world.hpp"

namespace dive::sim {

using model::kDegPerRad;

Eigen::Matrix2d design_input_matrix(const model::DivePlaneModel& plant, double au) {
  return au * control::input_matrix_in_controller_units(plant.input_matrix_rad());
}

control::DepthAutopilotParams depth_autopilot_params(const SimConfig& cfg, const control::SampleClockParams& clock) {
  return {cfg.autopilot, cfg.command, cfg.estimator, clock, cfg.plant.speed_ftps, cfg.plant};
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

namespace {
// One sample's answer of whichever law flies.
struct Answer {
  model::PlaneAngles command;
  control::Vector2 command_deg;
  double reference_ft;
};

// The LQR backup as the watchdog flies it: the first sample starts its reference at the vehicle
// (bumpless), each later one advances it by the time since the last answered sample.
class LqrPilot {
 public:
  LqrPilot(const SimConfig& cfg, const model::DivePlaneModel& plant)
      : lqr_(cfg.backup, plant), target_ft_(cfg.scenario.target_depth_ft), speed_ftps_(cfg.plant.speed_ftps) {}
  Answer update(const model::PlantState& measured, double t) {
    double dt = 0.0;
    if (!last_t_) lqr_.track_from(measured, controller_state(measured, speed_ftps_)(2), target_ft_);
    else dt = t - *last_t_;
    last_t_ = t;
    const model::PlaneAngles u = lqr_.update(measured, target_ft_, dt);
    return {u, control::Vector2(u.bow_rad * kDegPerRad, u.stern_rad * kDegPerRad), lqr_.reference_ft()};
  }
  [[nodiscard]] double reference_ft() const { return lqr_.reference_ft(); }

 private:
  control::BackupController lqr_;
  double target_ft_, speed_ftps_;
  std::optional<double> last_t_;
};
}  // namespace

SimResult run_scenario(const SimConfig& cfg, const std::function<void(const SimSample&)>& observer,
                       const MeasurementChannel& channel) {
  const auto& sc = cfg.scenario;
  model::World world({cfg.plant, cfg.disturbance, {}, cfg.sensor, sc.initial_depth_ft});
  std::optional<control::DepthAutopilot> autopilot;
  std::optional<LqrPilot> lqr;
  if (cfg.controller == Controller::l1) {
    autopilot.emplace(depth_autopilot_params(cfg, batch_clock(sc.sample_time_s)),
                      design_input_matrix(world.model(), sc.uncertainty_au));
    autopilot->set_target(sc.target_depth_ft, sc.max_depth_rate_ftps);
  } else {
    lqr.emplace(cfg, world.model());
  }
  MetricsAccumulator metrics(sc.target_depth_ft, sc.settling_band, sc.divergence_pitch_deg);

  const long steps = std::lround(sc.duration_s / sc.sample_time_s);
  const double dt = sc.sample_time_s;
  model::PlaneAngles command = world.applied();
  Answer last{command, control::Vector2::Zero(), sc.initial_depth_ft};
  SimResult result;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    // A sample the sensor model drops is not answered: the planes keep the last command (as the plant).
    if (const auto measured = world.measure()) {
      const model::PlantState seen = channel ? channel(*measured) : *measured;
      if (autopilot) {
        const auto out = autopilot->update({seen, t, world.applied()});
        last = {out.command, out.command_deg, out.reference_ft};
      } else {
        last = lqr->update(seen, t);
      }
      command = last.command;
      const model::PlantState& s = world.state();
      metrics.add(t, s.depth_ft, last.reference_ft, s.pitch_rad * kDegPerRad, last.command_deg(0), last.command_deg(1));
      if (observer)
        observer(SimSample{t, s, last.reference_ft, last.command_deg, last.command,
                           autopilot ? &autopilot->law_status() : nullptr, world.applied()});
      if (metrics.diverged()) {
        result.steps = k + 1;
        result.metrics = metrics.finish(sc.duration_s, sc.settle_hold_s);
        return result;
      }
    }
    world.step(command, dt);
  }
  const model::PlantState& s = world.state();
  if (autopilot) {
    const auto& law = autopilot->law_status();
    metrics.add(sc.duration_s, s.depth_ft, autopilot->reference_ft(), s.pitch_rad * kDegPerRad, law.command_deg(0),
                law.command_deg(1));
  } else {
    metrics.add(sc.duration_s, s.depth_ft, lqr->reference_ft(), s.pitch_rad * kDegPerRad, last.command_deg(0),
                last.command_deg(1));
  }
  result.steps = steps;
  result.metrics = metrics.finish(sc.duration_s, sc.settle_hold_s);
  return result;
}

}  // namespace dive::sim
