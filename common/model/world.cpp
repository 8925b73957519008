#include "model/world.hpp"

#include "model/units.hpp"

namespace dive::model {

World::World(const WorldParams& p)
    : model_(p.plant),
      disturbance_(p.disturbance),
      gusts_(p.gusts),
      actuator_(p.plant.plane_limit_deg * kRadPerDeg, p.plant.plane_rate_limit_degps * kRadPerDeg),
      command_delay_(p.plant.actuator_delay_s, actuator_.angles()),
      sensor_(p.sensor),
      state_{.depth_ft = p.initial_depth_ft},
      sensor_delay_(p.plant.sensor_delay_s, state_),
      sensed_(state_) {}

void World::step(const PlaneAngles& command, double dt_s) {
  const PlaneAngles applied = actuator_.apply(command_delay_.pass(command, dt_s), dt_s);
  Disturbance d = disturbance_.next(dt_s);
  if (!gusts_.empty()) {
    const Disturbance gust = gusts_.at(time_s_);
    d.force_z += gust.force_z;
    d.moment_m += gust.moment_m;
  }
  state_ = model_.step_rk4(state_, applied, d, dt_s);
  sensed_ = sensor_delay_.pass(state_, dt_s);
  ++steps_;
  // The time of step k is k * dt (not a running sum): the same as the plant publishes, so gust
  // times do not drift by rounding over long runs at a fixed step.
  time_s_ = static_cast<double>(steps_) * dt_s;
}

}  // namespace dive::model
