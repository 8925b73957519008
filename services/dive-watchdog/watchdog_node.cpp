#include "watchdog_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/mission.hpp"
#include "node/wire.hpp"

namespace dive::watchdog {
namespace {
namespace sv = supervision;
using model::kRadPerDeg;
constexpr auto kWaitSlice = std::chrono::milliseconds(20);  // supervisor update rate without traffic
// Ages are judged on awake time (control/awake_clock.hpp): a gap between two loop readings longer than
// two wait slices is the watchdog's own stall, counted as two slices.
constexpr double kAwakeMaxStepS = 2.0 * std::chrono::duration<double>(kWaitSlice).count();

static_assert(static_cast<int>(sv::Reason::TimeReset) == dive_REASON_TIME_RESET, "Reason must mirror idl/dive.idl");

dive_Mode to_wire(sv::Mode m) {
  switch (m) {
    case sv::Mode::Nominal: return dive_MODE_NOMINAL;
    case sv::Mode::Backup: return dive_MODE_BACKUP;
    case sv::Mode::Safe: return dive_MODE_SAFE;
  }
  return dive_MODE_SAFE;
}
}  // namespace

WatchdogNode::WatchdogNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg,
                           const node::ServiceConfig& svc, const config::WatchdogConfig& wd)
    : common_(common),
      svc_(svc),
      nominal_model_(sim_cfg.plant),
      backup_(wd.backup, nominal_model_),
      supervisor_(wd.supervisor),
      envelope_(sim_cfg.autopilot.omega1_radps, sim_cfg.autopilot.zeta1),
      safe_{svc.plant.safe_bow_deg * kRadPerDeg, svc.plant.safe_stern_deg * kRadPerDeg},
      dds_(common),
      request_topic_(dds::make_topic<dive_OperatorRequest>(dds_.participant, dds_.qos)),
      state_reader_(dds_.reader(dds_.state)),
      status_reader_(dds_.reader(dds_.status)),
      request_reader_(dds_.reader(request_topic_)),
      standby_writer_(dds_.writer(dds_.command, "command_backup")),
      override_writer_(dds_.writer(dds_.command, "command_override")),
      reference_writer_(dds_.writer(dds_.reference)),
      event_writer_(dds_.writer(dds_.event)),
      waitset_(dds_.participant),
      state_ready_(state_reader_),
      status_ready_(status_reader_),
      request_ready_(request_reader_),
      shutdown_(waitset_),
      clock_({.min_dt_s = svc.autopilot.min_dt_s, .max_dt_s = svc.autopilot.max_dt_s}),
      awake_(kAwakeMaxStepS),
      status_deadline_s_(wd.supervisor.status_deadline_s),
      heartbeat_(node::make_heartbeat(common)) {
  wire_limits_.plane_angle_max_rad = sim_cfg.plant.plane_limit_deg * kRadPerDeg;
  for (const dds::Entity* e : {static_cast<const dds::Entity*>(&state_ready_),
                               static_cast<const dds::Entity*>(&status_ready_),
                               static_cast<const dds::Entity*>(&request_ready_)})
    waitset_.attach(*e);
  dds::set_string(cmd_.vehicle_id, common.vehicle_id);
  dds::set_string(cmd_.source_id, "backup");
  dds::set_string(event_.vehicle_id, common.vehicle_id);
  spdlog::info("dive-watchdog: vehicle '{}' domain {}, recovery {} s, status deadline {} s", common.vehicle_id,
               common.domain, wd.supervisor.recovery_s, wd.supervisor.status_deadline_s);
}

double WatchdogNode::seconds_since(Clock::time_point t) const {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double WatchdogNode::awake_now_s() { return awake_.advance(seconds_since(started_at_)); }

void WatchdogNode::run() {
  publish(supervisor_.decision());
  while (!shutdown_.requested()) {
    waitset_.wait(kWaitSlice);
    const bool resume = take_operator_resume();
    take_status();
    adopt_mission_from_ack();
    resend_mission_if_missing();
    const bool nominal = supervisor_.mode() == sv::Mode::Nominal;
    for (const auto& s : state_reader_.take_counting(take_errors_)) {
      on_state(s, nominal);
      if (time_reset_detail_) restart_on_time_reset();
    }
    hold_planes_without_state();
    const double now = clock_.elapsed_s();  // vehicle time, never going back across plant restarts

    const auto in = inputs(resume);
    const auto decision = supervisor_.update(now, in);
    if (spdlog::should_log(spdlog::level::debug) && std::abs(now - last_debug_s_) >= 1.0) {
      last_debug_s_ = now;
      spdlog::debug("inputs: alive {} status_age {:.3f} finite {} pred {:.4f} bound 0x{:x} sat {}/{} model_err {:.3f} "
                    "gap {:.4f}",
                    in.autopilot_alive, in.status_age_s, in.autopilot_finite, in.prediction_error_norm,
                    in.at_projection_bound, in.bow_saturated, in.stern_saturated, in.model_tracking_error_m,
                    in.command_gap_rad);
    }
    if (!decision.changed) continue;
    publish(decision);
    if (decision.mode != sv::Mode::Nominal && cmd_seq_ > 0) take_planes_now(decision.mode);
  }
  spdlog::info("dive-watchdog: stopped in mode {} ({} override write failures, {} take errors, {:.2f} s not "
               "scheduled)", sv::to_string(supervisor_.mode()), override_write_failures_, take_errors_,
               awake_.stalled_s());
}

void WatchdogNode::count_invalid(const char* topic, const std::string& why) {
  if (++invalid_samples_ == 1 || invalid_samples_ % 100 == 0)
    spdlog::warn("invalid {} sample dropped: {} ({} invalid samples so far)", topic, why, invalid_samples_);
}

bool WatchdogNode::take_operator_resume() {
  bool resume = false;
  for (const auto& r : request_reader_.take_counting(take_errors_)) {
    if (const auto why = node::invalid_reason(r); !why.empty()) {
      count_invalid("operator request", why);
      continue;
    }
    if (dds::get_string(r.vehicle_id) == common_.vehicle_id && r.kind == dive_OPERATOR_RESUME) resume = true;
  }
  return resume;
}

void WatchdogNode::take_status() {
  for (const auto& s : status_reader_.take_counting(take_errors_))
    if (const auto why = node::invalid_reason(s); !why.empty()) {
      count_invalid("autopilot status", why);
    } else if (dds::get_string(s.vehicle_id) == common_.vehicle_id) {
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
      last_status_at_s_ = awake_now_s();
    }
}

// The mission is what the autopilot accepted last, whoever sent it and whatever its id (ids are the
// requester's own numbers: wall-clock stamps of several hosts, or a script's 1, 2, 3). Learned from the
// autopilot's status only, and only within the operating range; a status from an autopilot without a
// mission (just restarted) teaches nothing.
void WatchdogNode::adopt_mission_from_ack() {
  if (!last_status_ || !last_status_->has_mission) return;
  const double target_m = last_status_->target_depth_m;
  if (mission_ && mission_->request_id == last_status_->reference_request_id && mission_->target_depth_m == target_m)
    return;
  if (!std::isfinite(target_m) || target_m < svc_.autopilot.min_depth_m || target_m > svc_.autopilot.max_depth_m) {
    spdlog::warn("autopilot status reports request {} with target {} m outside [{}, {}] m: not adopted",
                 last_status_->reference_request_id, target_m, svc_.autopilot.min_depth_m, svc_.autopilot.max_depth_m);
    return;
  }
  dive_DepthReference adopted{};
  dds::set_string(adopted.vehicle_id, common_.vehicle_id);
  adopted.request_id = last_status_->reference_request_id;
  adopted.target_depth_m = target_m;
  adopted.mission_resend = true;
  target_ft_ = adopted.target_depth_m * node::kFtPerM;
  mission_ = adopted;
  spdlog::info("mission from the autopilot's acknowledgement: request {} (target {:.2f} m)", adopted.request_id,
               adopted.target_depth_m);
}

// Only an autopilot that reports no mission (a restarted one) gets it again; one that has any mission,
// older or newer by id, is never overridden (and ignores a re-send anyway: node/mission.hpp).
void WatchdogNode::resend_mission_if_missing() {
  if (!mission_ || !last_status_ || last_status_->has_mission) return;
  if (last_resend_ && seconds_since(*last_resend_) <= node::kMissionResendIntervalS) return;
  spdlog::info("autopilot reports no mission: re-sending request {} (target {:.2f} m)", mission_->request_id,
               mission_->target_depth_m);
  mission_->stamp_ns = dds::wall_clock_ns();
  mission_->seq += 1;
  if (!reference_writer_.try_write(*mission_)) spdlog::warn("mission re-send write failed; retrying in {} s",
                                                            node::kMissionResendIntervalS);
  last_resend_ = Clock::now();
}

void WatchdogNode::on_state(const dive_VehicleState& s, bool nominal) {
  if (!node::valid_string(s.vehicle_id) || dds::get_string(s.vehicle_id) != common_.vehicle_id) return;
  if (!node::finite(s)) {  // counted as no valid state; its time is not trusted
    last_state_ = s;
    return;
  }
  // Finite but impossible (negative or absurd sim time, planes beyond their travel): dropped, its time
  // never reaches the sample clock, so it can neither reset nor jump the timeline.
  if (const auto why = node::invalid_reason(s, wire_limits_); !why.empty()) {
    count_invalid("vehicle state", why);
    return;
  }
  const auto tick = clock_.observe(s.sim_time_s);
  using Verdict = control::SampleClock::Verdict;
  if (tick.verdict == Verdict::Repeat) return;  // republished step: already answered
  const double dt = tick.dt_s;
  last_state_at_s_ = awake_now_s();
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
  if (tick.verdict == Verdict::First || tick.verdict == Verdict::Reset) backup_.track_from(ps, rate_ft);
  // Backup: slaved to the vehicle while the autopilot drives, so a take-over starts from here.
  if (nominal) backup_.track_from(ps, rate_ft);
  const auto u = backup_.update(ps, *target_ft_, dt);
  // Reference-model envelope on the autopilot's own reference h_r.
  if (nominal && last_status_ && tick.verdict == Verdict::Step) {
    envelope_.step(last_status_->reference_depth_m, dt);
    envelope_error_m_ = s.depth_m - envelope_.depth();
  } else {
    envelope_.reset(s.depth_m, s.depth_rate_mps);
    envelope_error_m_ = 0.0;
  }
  const bool safe = supervisor_.mode() == sv::Mode::Safe;
  const auto planes = safe ? safe_ : u;
  cmd_.step = s.step;
  cmd_.bow_rad = planes.bow_rad;
  cmd_.stern_rad = planes.stern_rad;
  cmd_.seq = ++cmd_seq_;
  cmd_.stamp_ns = dds::wall_clock_ns();
  dds::set_string(cmd_.source_id, safe ? "safe" : "backup");
  if (nominal) {
    if (!standby_writer_.try_write(cmd_)) spdlog::debug("standby command write failed at step {}", s.step);
  } else {
    write_override();
  }
  heartbeat_.beat();
  last_state_ = s;
}

sv::SupervisorInputs WatchdogNode::inputs(bool operator_resume) {
  sv::SupervisorInputs in;
  const double awake_s = awake_now_s();
  in.state_age_s = awake_s - last_state_at_s_.value_or(0.0);  // none yet: since start
  in.state_finite = !last_state_ || node::finite(*last_state_);
  if (last_state_) {
    in.depth_m = last_state_->depth_m;
    in.pitch_rad = last_state_->pitch_rad;
    in.depth_rate_mps = last_state_->depth_rate_mps;
  }
  // Cyclone's liveliness leases run out while this process is stopped and its receive thread cannot renew
  // them: for one status deadline after its own stall the watchdog judges on the deadline alone.
  in.autopilot_alive = status_reader_.liveliness_changed().alive_count > 0 ||
                       awake_.since_last_stall_s() < status_deadline_s_;
  in.status_age_s = awake_s - last_status_at_s_.value_or(0.0);
  if (last_status_) {
    in.autopilot_finite = last_status_->healthy;
    in.prediction_error_norm = last_status_->prediction_error_norm;
    in.at_projection_bound = last_status_->at_projection_bound;
    // Saturation only counts while the law drives; while tracking the backup its flags are the backup's.
    in.bow_saturated = last_status_->in_control && last_status_->bow_saturated;
    in.stern_saturated = last_status_->in_control && last_status_->stern_saturated;
  }
  // Hand-back gap: the law's command answering state s against the planes applied in state s. While the
  // backup drives, the law restarts every step from the applied planes, so this is the step the planes
  // would take if the law got them now: the bump. The latest status and the latest state can be several
  // steps apart; under plane work that mismatch alone exceeded the bumpless step (BACKUP for minutes).
  if (last_state_) applied_by_step_[last_state_->step % kGapRingSize] =
      PlanesAtStep{last_state_->step, last_state_->bow_applied_rad, last_state_->stern_applied_rad};
  if (last_status_) law_by_step_[last_status_->step % kGapRingSize] =
      PlanesAtStep{last_status_->step, last_status_->bow_command_rad, last_status_->stern_command_rad};
  std::optional<std::uint64_t> paired;
  for (const auto& law : law_by_step_) {
    if (!law || (paired && law->step <= *paired)) continue;
    const auto& applied = applied_by_step_[law->step % kGapRingSize];
    if (!applied || applied->step != law->step) continue;
    paired = law->step;
    command_gap_rad_ = std::max(std::abs(law->bow_rad - applied->bow_rad), std::abs(law->stern_rad - applied->stern_rad));
  }
  in.command_gap_rad = command_gap_rad_;  // no new pair: the last one stands
  in.model_tracking_error_m = envelope_error_m_;
  in.operator_resume = operator_resume;
  return in;
}

// Every transition is published once (transient-local: late joiners get the current mode) and logged once.
void WatchdogNode::publish(const sv::SupervisorDecision& decision) {
  spdlog::warn("mode {} ({}): {}", sv::to_string(decision.mode), sv::to_string(decision.reason), decision.detail);
  if (decision.mode == sv::Mode::Nominal && override_registered_) {
    // Hand the planes back to the autopilot's writer; if this fails the override's lease frees them.
    if (const auto w = override_writer_.try_unregister_instance(cmd_); !w) spdlog::warn("{}", w.message("dive/hydroplane_command"));
    override_registered_ = false;
  }
  event_.mode = to_wire(decision.mode);
  event_.reason = static_cast<dive_Reason>(decision.reason);
  event_.since_ns = dds::wall_clock_ns();
  event_.stamp_ns = event_.since_ns;
  event_.seq = ++event_seq_;
  dds::set_string_truncated(event_.detail, decision.detail);
  if (!event_writer_.try_write(event_)) spdlog::error("mode event write failed: {}", decision.detail);
}

// Takes the planes at once with the last computed command rather than at the next state sample.
void WatchdogNode::take_planes_now(sv::Mode mode) {
  if (mode == sv::Mode::Safe) {
    cmd_.bow_rad = safe_.bow_rad;
    cmd_.stern_rad = safe_.stern_rad;
    dds::set_string(cmd_.source_id, "safe");
  }
  cmd_.seq = ++cmd_seq_;
  cmd_.stamp_ns = dds::wall_clock_ns();
  write_override();
}

// The override writer holds the planes outside NOMINAL: a write that fails is counted and retried at the
// next state or wait slice, never fatal.
void WatchdogNode::write_override() {
  if (override_writer_.try_write(cmd_)) {
    override_registered_ = true;
    last_override_write_ = Clock::now();
  } else if (++override_write_failures_ == 1 || override_write_failures_ % 100 == 0) {
    spdlog::warn("override command write failed ({} so far)", override_write_failures_);
  }
}

// BACKUP and SAFE last as long as they last, with or without vehicle states (SAFE is often entered
// because the states stopped): the held command is rewritten every wait slice, so the override keeps
// ownership and its lease, and the plant never falls back to a weaker writer's command.
void WatchdogNode::hold_planes_without_state() {
  const auto mode = supervisor_.mode();
  if (mode == sv::Mode::Nominal || cmd_seq_ == 0) return;
  if (last_override_write_ && seconds_since(*last_override_write_) < std::chrono::duration<double>(kWaitSlice).count())
    return;
  take_planes_now(mode);
}

// A restarted plant: the supervisor starts afresh in BACKUP (TIME_RESET, not an autopilot fault), the
// backup already holds the new vehicle (on_state), and the autopilot earns the planes back through the
// normal recovery path once it has re-initialised on the new time too.
void WatchdogNode::restart_on_time_reset() {
  spdlog::warn("{}", *time_reset_detail_);
  const auto decision = supervisor_.restart(clock_.elapsed_s(), *time_reset_detail_);
  time_reset_detail_.reset();
  envelope_error_m_ = 0.0;
  publish(decision);
  take_planes_now(decision.mode);
}

}  // namespace dive::watchdog
