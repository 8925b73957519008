#include "sim/batch_watchdog.hpp"

#include <cmath>

#include "model/units.hpp"

namespace dive::sim {

namespace sv = supervision;

BatchWatchdog::BatchWatchdog(const BatchWatchdogParams& p, const model::DivePlaneModel& nominal_model)
    : p_(p),
      backup_(p.backup, nominal_model),
      supervisor_(p.supervisor),
      envelope_(p.envelope_omega_radps, p.envelope_zeta),
      clock_(p.clock) {}

model::PlaneAngles BatchWatchdog::cycle(const std::optional<AutopilotReport>& status, const VehicleReport& state,
                                        double step_s) {
  // on_status: the latest status; adopt_mission_from_ack: its mission is the backup's target.
  if (status) {
    last_status_ = status;
    if (status->target_depth_m) target_ft_ = model::ft_from_m(*status->target_depth_m);
  }
  // begin_cycle: the mode the state is answered in.
  const bool nominal = supervisor_.mode() == sv::Mode::Nominal;
  model::PlaneAngles planes = on_state(state, nominal);
  // end_cycle: the supervisor on the vehicle's time. A transition to SAFE writes the safe planes at once
  // (take_planes_now); one to BACKUP writes the backup's command just computed.
  const auto decision = supervisor_.update(clock_.elapsed_s(), inputs(state, step_s));
  if (decision.changed && decision.mode == sv::Mode::Safe) planes = p_.safe;
  return planes;
}

model::PlaneAngles BatchWatchdog::on_state(const VehicleReport& v, bool nominal) {
  const auto tick = clock_.observe(v.time_s);
  using Verdict = control::SampleClock::Verdict;
  const double rate_ft = model::ftps_from_mps(v.depth_rate_mps);
  const double depth_m = model::m_from_ft(v.state.depth_ft);
  if (!target_ft_) target_ft_ = v.state.depth_ft;
  // First sample: the backup holds where the vehicle is; NOMINAL: slaved to it for a bumpless take-over.
  if (tick.verdict == Verdict::First || nominal) backup_.track_from(v.state, rate_ft, *target_ft_);
  const model::PlaneAngles u = backup_.update(v.state, *target_ft_, tick.dt_s);
  // Reference-model envelope on the autopilot's own reference h_r, only while it drives.
  if (nominal && last_status_ && tick.verdict == Verdict::Step) {
    envelope_.step(last_status_->reference_depth_m, tick.dt_s);
    envelope_error_m_ = depth_m - envelope_.depth();
  } else {
    envelope_.reset(depth_m, v.depth_rate_mps);
    envelope_error_m_ = 0.0;
  }
  return supervisor_.mode() == sv::Mode::Safe ? p_.safe : u;
}

sv::SupervisorInputs BatchWatchdog::inputs(const VehicleReport& v, double step_s) {
  sv::SupervisorInputs in;
  in.state_age_s = step_s;
  in.state_finite = std::isfinite(v.state.depth_ft) && std::isfinite(v.state.pitch_rad) &&
                    std::isfinite(v.state.heave_ftps) && std::isfinite(v.state.pitch_rate_radps);
  in.depth_m = model::m_from_ft(v.state.depth_ft);
  in.pitch_rad = v.state.pitch_rad;
  in.depth_rate_mps = v.depth_rate_mps;
  in.autopilot_alive = true;
  in.status_age_s = step_s;
  if (last_status_) sv::read_status(in, *last_status_);
  gap_.applied(v.step, v.applied);
  if (last_status_) gap_.law(last_status_->step, last_status_->command);
  in.command_gap_rad = gap_.gap_rad();
  in.model_tracking_error_m = envelope_error_m_;
  in.target_depth_m = target_ft_ ? model::m_from_ft(*target_ft_) : in.depth_m;  // no target yet: no progress verdict
  return in;
}

}  // namespace dive::sim
