#include "watchdog_lane.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/mission.hpp"

namespace dive::watchdog {
namespace {
namespace sv = supervision;
using model::kRadPerDeg;
constexpr double kWaitSliceS = std::chrono::duration<double>(WatchdogLane::kWaitSlice).count();

static_assert(static_cast<int>(sv::Reason::TimeReset) == dive_REASON_TIME_RESET, "Reason must mirror idl/dive.idl");

dive_Mode to_wire(sv::Mode m) {
  switch (m) {
    case sv::Mode::Nominal: return dive_MODE_NOMINAL;
    case sv::Mode::Backup: return dive_MODE_BACKUP;
    case sv::Mode::Safe: return dive_MODE_SAFE;
  }
  return dive_MODE_SAFE;
}
// The fields the supervisor judges, as the batch watchdog gets them (supervision/autopilot_report.hpp).
sv::AutopilotReport report_of(const dive_AutopilotStatus& s) {
  sv::AutopilotReport r;
  r.step = s.step;
  r.healthy = s.healthy;
  r.prediction_error_norm = s.prediction_error_norm;
  r.at_projection_bound = s.at_projection_bound;
  r.bow_saturated = s.bow_saturated;
  r.stern_saturated = s.stern_saturated;
  r.in_control = s.in_control;
  r.reference_depth_m = s.reference_depth_m;
  r.command = {s.bow_command_rad, s.stern_command_rad};
  if (s.has_mission) r.target_depth_m = s.target_depth_m;
  return r;
}

}  // namespace

void InvalidSamples::count(const char* topic, const std::string& why) {
  if (++count_ == 1 || count_ % 100 == 0)
    spdlog::warn("invalid {} sample dropped: {} ({} invalid samples so far)", topic, why, count_);
}

WatchdogLane::WatchdogLane(std::string vehicle_id, std::string log_prefix, const sim::SimConfig& sim_cfg,
                           const model::DivePlaneModel& nominal_model, const node::ServiceConfig& svc,
                           const config::WatchdogConfig& wd, const LaneWriters& writers, InvalidSamples& invalid,
                           bool sequenced)
    : vehicle_id_(std::move(vehicle_id)),
      log_(std::move(log_prefix)),
      svc_(svc),
      writers_(writers),
      invalid_(invalid),
      backup_(wd.backup, nominal_model),
      supervisor_(wd.supervisor),
      envelope_(sim_cfg.autopilot.omega1_radps, sim_cfg.autopilot.zeta1),
      safe_{svc.plant.safe_bow_deg * kRadPerDeg, svc.plant.safe_stern_deg * kRadPerDeg},
      status_deadline_s_(wd.supervisor.status_deadline_s),
      clock_({.min_dt_s = svc.autopilot.min_dt_s, .max_dt_s = svc.autopilot.max_dt_s}),
      sequenced_(sequenced),
      state_timeout_s_(wd.supervisor.state_timeout_s) {
  wire_limits_.plane_angle_max_rad = sim_cfg.plant.plane_limit_deg * kRadPerDeg;
  dds::set_string(cmd_.vehicle_id, vehicle_id_);
  dds::set_string(cmd_.source_id, "backup");
  dds::set_string(event_.vehicle_id, vehicle_id_);
}

double WatchdogLane::seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void WatchdogLane::start() {
  last_cycle_ = Clock::now();
  publish(supervisor_.decision());
}

void WatchdogLane::on_status(const dive_AutopilotStatus& s, bool valid_data, bool instance_alive,
                             std::uint64_t publication_handle, double awake_s) {
  autopilot_instance_alive_ = instance_alive;
  if (!valid_data) return;
  status_writer_ = publication_handle;
  // A status sequence that starts again is a new autopilot process: one killed and restarted
  // faster than the status deadline (a lockstep plant waits for it) must still earn the planes.
  if (last_status_ && s.seq <= last_status_->seq) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "autopilot restarted (status seq %llu after %llu)",
                  static_cast<unsigned long long>(s.seq), static_cast<unsigned long long>(last_status_->seq));
    const auto decision = supervisor_.autopilot_restarted(clock_.elapsed_s(), buf);
    if (decision.changed) {
      publish(decision);
      take_planes_now(decision.mode);
    }
  }
  last_status_ = s;
  last_status_at_s_ = awake_s;
}

void WatchdogLane::begin_cycle() {
  adopt_mission_from_ack();
  resend_mission_if_missing();
  nominal_this_cycle_ = supervisor_.mode() == sv::Mode::Nominal;
}

// The mission is what the autopilot accepted last, whoever sent it and whatever its id (ids are the
// requester's own numbers: wall-clock stamps of several hosts, or a script's 1, 2, 3). Learned from the
// autopilot's status only, and only within the operating range; a status from an autopilot without a
// mission (just restarted) teaches nothing.
void WatchdogLane::adopt_mission_from_ack() {
  if (!last_status_ || !last_status_->has_mission) return;
  const double target_m = last_status_->target_depth_m;
  if (mission_ && mission_->request_id == last_status_->reference_request_id && mission_->target_depth_m == target_m)
    return;
  if (!std::isfinite(target_m) || target_m < svc_.autopilot.min_depth_m || target_m > svc_.autopilot.max_depth_m) {
    spdlog::warn("{}autopilot status reports request {} with target {} m outside [{}, {}] m: not adopted", log_,
                 last_status_->reference_request_id, target_m, svc_.autopilot.min_depth_m, svc_.autopilot.max_depth_m);
    return;
  }
  dive_DepthReference adopted{};
  dds::set_string(adopted.vehicle_id, vehicle_id_);
  adopted.request_id = last_status_->reference_request_id;
  adopted.target_depth_m = target_m;
  adopted.mission_resend = true;
  target_ft_ = adopted.target_depth_m * node::kFtPerM;
  mission_ = adopted;
  spdlog::info("{}mission from the autopilot's acknowledgement: request {} (target {:.2f} m)", log_,
               adopted.request_id, adopted.target_depth_m);
}

// Only an autopilot that reports no mission (a restarted one) gets it again; one that has any mission,
// older or newer by id, is never overridden (and ignores a re-send anyway: node/mission.hpp).
void WatchdogLane::resend_mission_if_missing() {
  if (!mission_ || !last_status_ || last_status_->has_mission) return;
  if (last_resend_ && seconds_since(*last_resend_) <= node::kMissionResendIntervalS) return;
  spdlog::info("{}autopilot reports no mission: re-sending request {} (target {:.2f} m)", log_, mission_->request_id,
               mission_->target_depth_m);
  mission_->stamp_ns = dds::wall_clock_ns();
  mission_->seq = references_written_ + 1;  // this writer's count, whichever mission it re-sends
  if (writers_.reference.try_write(*mission_))
    ++references_written_;
  else
    spdlog::warn("{}mission re-send write failed; retrying in {} s", log_, node::kMissionResendIntervalS);
  last_resend_ = Clock::now();
}

bool WatchdogLane::on_state(const dive_VehicleState& s, double awake_s) {
  if (!node::finite(s)) {  // counted as no valid state; its time is not trusted
    last_state_ = s;
    return false;
  }
  // Finite but impossible (negative or absurd sim time, planes beyond their travel): dropped, its time
  // never reaches the sample clock, so it can neither reset nor jump the timeline.
  if (const auto why = node::invalid_reason(s, wire_limits_); !why.empty()) {
    invalid_.count("vehicle state", why);
    return false;
  }
  const auto tick = clock_.observe(s.sim_time_s);
  using Verdict = control::SampleClock::Verdict;
  if (tick.verdict == Verdict::Repeat) {  // republished step: already answered
    // Sequenced lockstep: a plant that republishes (waiting, or at a hold point) is alive.
    if (sequenced_) last_state_at_s_ = awake_s;
    return false;
  }
  const bool nominal = nominal_this_cycle_;
  const double dt = tick.dt_s;
  last_state_at_s_ = awake_s;
  if (tick.verdict == Verdict::Reset) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "vehicle time went back from %.2f s to %.2f s (plant restarted): re-initialised",
                  tick.previous_time_s, s.sim_time_s);
    time_reset_detail_ = buf;
  }
  const auto ps = node::plant_state_from(s);
  const double rate_ft = s.depth_rate_mps * node::kFtPerM;
  if (!target_ft_) target_ft_ = ps.depth_ft;
  // First sample or a new vehicle time: the backup holds where the vehicle is.
  if (tick.verdict == Verdict::First || tick.verdict == Verdict::Reset) backup_.track_from(ps, rate_ft, *target_ft_);
  // Backup: slaved to the vehicle while the autopilot drives, so a take-over starts from here.
  if (nominal) backup_.track_from(ps, rate_ft, *target_ft_);
  const auto u = backup_.update(ps, *target_ft_, dt);
  // Reference-model envelope on the autopilot's own reference h_r.
  if (nominal && last_status_ && tick.verdict == Verdict::Step) {
    envelope_.step(last_status_->reference_depth_m, dt);
    envelope_error_m_ = s.depth_m - envelope_.depth();
  } else {
    envelope_.reset(s.depth_m, s.depth_rate_mps);
    envelope_error_m_ = 0.0;
  }
  backup_planes_ = u;
  const bool safe = supervisor_.mode() == sv::Mode::Safe;
  const auto planes = safe ? safe_ : u;
  cmd_.step = s.step;
  cmd_.bow_rad = planes.bow_rad;
  cmd_.stern_rad = planes.stern_rad;
  cmd_.stamp_ns = dds::wall_clock_ns();
  has_command_ = true;
  dds::set_string(cmd_.source_id, safe ? "safe" : "backup");
  if (sequenced_) {
    // Answered by process_ready once the verdict for this state is made.
  } else if (nominal) {
    write_standby();
  } else {
    write_override();
  }
  last_state_ = s;
  if (time_reset_detail_) restart_on_time_reset();
  return true;
}

void WatchdogLane::end_cycle(double awake_s, double since_last_stall_s, bool writer_alive) {
  last_cycle_ = Clock::now();
  if (!sequenced_) hold_planes_without_state();  // sequenced: no ownership to keep, every state is answered
  const double now = clock_.elapsed_s();  // vehicle time, never going back across plant restarts
  const auto in = inputs(awake_s, since_last_stall_s, writer_alive);
  resume_requested_ = false;
  const auto decision = supervisor_.update(now, in);
  if (spdlog::should_log(spdlog::level::debug) && std::abs(now - last_debug_s_) >= 1.0) {
    last_debug_s_ = now;
    spdlog::debug("{}inputs: alive {} status_age {:.3f} finite {} pred {:.4f} bound 0x{:x} sat {}/{} model_err {:.3f} "
                  "gap {:.4f}",
                  log_, in.autopilot_alive, in.status_age_s, in.autopilot_finite, in.prediction_error_norm,
                  in.at_projection_bound, in.bow_saturated, in.stern_saturated, in.model_tracking_error_m,
                  in.command_gap_rad);
  }
  if (!decision.changed) return;
  publish(decision);
  if (decision.mode != sv::Mode::Nominal && has_command_) take_planes_now(decision.mode);
}

sv::SupervisorInputs WatchdogLane::inputs(double awake_s, double since_last_stall_s, bool writer_alive) {
  sv::SupervisorInputs in;
  in.state_age_s = awake_s - last_state_at_s_.value_or(0.0);  // none yet: since start
  in.state_finite = !last_state_ || node::finite(*last_state_);
  if (last_state_) {
    in.depth_m = last_state_->depth_m;
    in.pitch_rad = last_state_->pitch_rad;
    in.depth_rate_mps = last_state_->depth_rate_mps;
  }
  // Cyclone's liveliness leases run out while this process is stopped and its receive thread cannot renew
  // them: for one status deadline after its own stall the watchdog judges on the deadline alone.
  in.autopilot_alive = (writer_alive && autopilot_instance_alive_) || since_last_stall_s < status_deadline_s_;
  in.status_age_s = awake_s - last_status_at_s_.value_or(0.0);
  if (sequenced_) {
    // Judged by step, not by wall time: the status of this very state is in (fresh), or it is missing
    // (a missed deadline). The first state a watchdog judges is never paired: whether the autopilot's
    // answer to it came before the watchdog's own copy of the state is a race.
    const bool paired = last_status_ && last_state_ && last_answered_step_ && last_status_->step == last_state_->step;
    in.status_age_s = paired ? 0.0
                             : std::max(in.status_age_s, std::nextafter(status_deadline_s_, std::numeric_limits<double>::infinity()));
  }
  if (last_status_) sv::read_status(in, report_of(*last_status_));
  // Hand-back gap (supervision::HandbackGap): the law's answer to state s against the planes applied in s.
  if (last_state_) gap_.applied(last_state_->step, {last_state_->bow_applied_rad, last_state_->stern_applied_rad});
  if (last_status_) gap_.law(last_status_->step, {last_status_->bow_command_rad, last_status_->stern_command_rad});
  in.command_gap_rad = gap_.gap_rad();
  in.model_tracking_error_m = envelope_error_m_;
  in.target_depth_m = target_ft_ ? *target_ft_ / node::kFtPerM : in.depth_m;  // no target yet: no progress verdict
  in.operator_resume = resume_requested_;
  return in;
}

// Every transition is published once (transient-local: late joiners get the current mode) and logged once.
void WatchdogLane::publish(const sv::SupervisorDecision& decision) {
  spdlog::warn("{}mode {} ({}): {}", log_, sv::to_string(decision.mode), sv::to_string(decision.reason),
               decision.detail);
  if (decision.mode == sv::Mode::Nominal && override_registered_) {
    // Hand this vehicle's planes back to its autopilot's writer; if this fails the override's lease frees them.
    if (const auto w = writers_.override_command.try_unregister_instance(cmd_); !w)
      spdlog::warn("{}{}", log_, w.message("dive/hydroplane_command"));
    override_registered_ = false;
  }
  event_.mode = to_wire(decision.mode);
  event_.reason = static_cast<dive_Reason>(decision.reason);
  event_.since_ns = dds::wall_clock_ns();
  event_.stamp_ns = event_.since_ns;
  event_.seq = events_written_ + 1;
  dds::set_string_truncated(event_.detail, decision.detail);
  if (writers_.event.try_write(event_)) ++events_written_;
  else spdlog::error("{}mode event write failed: {}", log_, decision.detail);
}

// Takes the planes at once with the last computed command rather than at the next state sample.
void WatchdogLane::take_planes_now(sv::Mode mode) {
  if (mode == sv::Mode::Safe) {
    cmd_.bow_rad = safe_.bow_rad;
    cmd_.stern_rad = safe_.stern_rad;
    dds::set_string(cmd_.source_id, "safe");
  }
  cmd_.stamp_ns = dds::wall_clock_ns();
  write_override();
}

// The override writer holds the planes outside NOMINAL: a write that fails is counted and retried at the
// next state or wait slice, never fatal.
// Standby and override are two DDS writers: each numbers its own samples (seq 1, 2, ... among those it
// wrote), as a recorder counts them per writer. One counter for both made every sample of the other writer
// a gap in each one's sequence.
void WatchdogLane::write_standby() {
  cmd_.seq = standby_written_ + 1;
  if (writers_.standby.try_write(cmd_)) ++standby_written_;
  else spdlog::debug("{}standby command write failed at step {}", log_, cmd_.step);
}

void WatchdogLane::write_override() {
  cmd_.seq = override_written_ + 1;
  if (writers_.override_command.try_write(cmd_)) {
    ++override_written_;
    override_registered_ = true;
    last_override_write_ = Clock::now();
  } else if (++override_write_failures_ == 1 || override_write_failures_ % 100 == 0) {
    spdlog::warn("{}override command write failed ({} so far)", log_, override_write_failures_);
  }
}

// BACKUP and SAFE last as long as they last, with or without vehicle states (SAFE is often entered
// because the states stopped): the held command is rewritten every wait slice, so the override keeps
// ownership of this vehicle's instance and the writer's lease, and the plant never falls back to a
// weaker writer's command.
void WatchdogLane::hold_planes_without_state() {
  const auto mode = supervisor_.mode();
  if (mode == sv::Mode::Nominal || !has_command_) return;
  if (last_override_write_ && seconds_since(*last_override_write_) < kWaitSliceS) return;
  take_planes_now(mode);
}

// A restarted plant: the supervisor starts afresh in BACKUP (TIME_RESET, not an autopilot fault), the
// backup already holds the new vehicle (on_state), and the autopilot earns the planes back through the
// normal recovery path once it has re-initialised on the new time too.
void WatchdogLane::restart_on_time_reset() {
  spdlog::warn("{}{}", log_, *time_reset_detail_);
  const auto decision = supervisor_.restart(clock_.elapsed_s(), *time_reset_detail_);
  time_reset_detail_.reset();
  envelope_error_m_ = 0.0;
  publish(decision);
  take_planes_now(decision.mode);
}

bool WatchdogLane::status_in_for(std::uint64_t step, double awake_s) const {
  if (!last_status_ || !last_answered_step_) return true;  // no autopilot heard, or the first state
  if (last_status_->step >= step) return true;
  // Expected only from an autopilot that answered the state before: one that is dead, or restarted
  // and not yet on the stream, is not waited for at every step.
  if (last_status_->step != *last_answered_step_) return true;
  return awake_s - last_status_at_s_.value_or(0.0) > status_deadline_s_;
}

int WatchdogLane::process_ready(double awake_s, double since_last_stall_s, bool writer_alive) {
  int answered = 0;
  while (!pending_.empty()) {
    const dive_VehicleState s = pending_.front();
    if (!status_in_for(s.step, awake_s)) break;
    pending_.pop_front();
    begin_cycle();
    if (!on_state(s, awake_s)) continue;
    end_cycle(awake_s, since_last_stall_s, writer_alive);
    answer();
    last_answered_step_ = s.step;
    ++answered;
  }
  return answered;
}

bool WatchdogLane::plant_silent(double awake_s) const {
  return awake_s - last_state_at_s_.value_or(0.0) > state_timeout_s_;
}

// The answer to the last state, after the verdict on it: the standby writer when NOMINAL (the plant then
// takes the autopilot's answer to the same step), the override with the backup's or the safe planes else.
void WatchdogLane::answer() {
  const auto mode = supervisor_.mode();
  const bool safe = mode == sv::Mode::Safe;
  const auto planes = safe ? safe_ : backup_planes_;
  cmd_.bow_rad = planes.bow_rad;
  cmd_.stern_rad = planes.stern_rad;
  dds::set_string(cmd_.source_id, safe ? "safe" : "backup");
  cmd_.stamp_ns = dds::wall_clock_ns();
  if (mode == sv::Mode::Nominal) {
    write_standby();
  } else {
    write_override();
  }
}

}  // namespace dive::watchdog
