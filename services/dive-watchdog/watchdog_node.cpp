#include "watchdog_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/wire.hpp"

namespace dive::watchdog {
namespace {
namespace sv = supervision;
using model::kRadPerDeg;
constexpr auto kWaitSlice = std::chrono::milliseconds(20);  // supervisor update rate without traffic
constexpr double kResendIntervalS = 1.0;                   // between re-sends of the mission

static_assert(static_cast<int>(sv::Reason::Recovered) == dive_REASON_RECOVERED, "Reason must mirror idl/dive.idl");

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
      qos_(dds::load_qos_profiles(common.config_dir + "/qos.yaml")),
      participant_(common.domain),
      state_topic_(dds::make_topic<dive_VehicleState>(participant_, qos_)),
      command_topic_(dds::make_topic<dive_HydroplaneCommand>(participant_, qos_)),
      reference_topic_(dds::make_topic<dive_DepthReference>(participant_, qos_)),
      status_topic_(dds::make_topic<dive_AutopilotStatus>(participant_, qos_)),
      event_topic_(dds::make_topic<dive_SupervisorEvent>(participant_, qos_)),
      request_topic_(dds::make_topic<dive_OperatorRequest>(participant_, qos_)),
      state_reader_(participant_, state_topic_, dds::profile_for<dive_VehicleState>(qos_)),
      status_reader_(participant_, status_topic_, dds::profile_for<dive_AutopilotStatus>(qos_)),
      reference_reader_(participant_, reference_topic_, dds::profile_for<dive_DepthReference>(qos_)),
      request_reader_(participant_, request_topic_, dds::profile_for<dive_OperatorRequest>(qos_)),
      standby_writer_(participant_, command_topic_, dds::find_profile(qos_, "command_backup")),
      override_writer_(participant_, command_topic_, dds::find_profile(qos_, "command_override")),
      reference_writer_(participant_, reference_topic_, dds::profile_for<dive_DepthReference>(qos_)),
      event_writer_(participant_, event_topic_, dds::profile_for<dive_SupervisorEvent>(qos_)),
      waitset_(participant_),
      state_ready_(state_reader_),
      status_ready_(status_reader_),
      reference_ready_(reference_reader_),
      request_ready_(request_reader_),
      shutdown_(waitset_) {
  for (const dds::Entity* e : {static_cast<const dds::Entity*>(&state_ready_),
                               static_cast<const dds::Entity*>(&status_ready_),
                               static_cast<const dds::Entity*>(&reference_ready_),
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

void WatchdogNode::run() {
  publish(supervisor_.decision());
  while (!shutdown_.requested()) {
    waitset_.wait(kWaitSlice);
    const double now = last_state_ ? last_state_->sim_time_s : 0.0;
    const bool resume = take_operator_resume();
    take_references();
    take_status();
    adopt_mission_from_ack();
    resend_mission_if_missing();
    const bool nominal = supervisor_.mode() == sv::Mode::Nominal;
    for (const auto& s : state_reader_.take()) on_state(s, nominal);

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
  spdlog::info("dive-watchdog: stopped in mode {}", sv::to_string(supervisor_.mode()));
}

bool WatchdogNode::take_operator_resume() {
  bool resume = false;
  for (const auto& r : request_reader_.take())
    if (dds::get_string(r.vehicle_id) == common_.vehicle_id && r.kind == dive_OPERATOR_RESUME) resume = true;
  return resume;
}

void WatchdogNode::take_references() {
  for (const auto& r : reference_reader_.take())
    if (dds::get_string(r.vehicle_id) == common_.vehicle_id && std::isfinite(r.target_depth_m) &&
        r.target_depth_m >= svc_.autopilot.min_depth_m && r.target_depth_m <= svc_.autopilot.max_depth_m) {
      target_ft_ = r.target_depth_m * node::kFtPerM;
      mission_ = r;
    }
}

void WatchdogNode::take_status() {
  for (const auto& s : status_reader_.take())
    if (dds::get_string(s.vehicle_id) == common_.vehicle_id) {
      last_status_ = s;
      last_status_at_ = Clock::now();
    }
}

// The operator's request can reach the autopilot and not the watchdog (divectl exits once the
// autopilot acknowledged, possibly before the watchdog's reader matched): adopt the mission from
// the autopilot's acknowledgement, so a later restart gets the target now flown.
void WatchdogNode::adopt_mission_from_ack() {
  if (!last_status_ || last_status_->reference_request_id <= (mission_ ? mission_->request_id : 0) ||
      !std::isfinite(last_status_->target_depth_m))
    return;
  dive_DepthReference adopted{};
  dds::set_string(adopted.vehicle_id, common_.vehicle_id);
  adopted.request_id = last_status_->reference_request_id;
  adopted.target_depth_m = last_status_->target_depth_m;
  target_ft_ = adopted.target_depth_m * node::kFtPerM;
  mission_ = adopted;
  spdlog::info("mission from the autopilot's acknowledgement: request {} (target {:.2f} m)", adopted.request_id,
               adopted.target_depth_m);
}

// Request ids are creation times (divectl stamps them), so "older than the mission" is a plain
// comparison; a newer id means the autopilot already has a request the watchdog has yet to see.
void WatchdogNode::resend_mission_if_missing() {
  if (!mission_ || !last_status_ || last_status_->reference_request_id >= mission_->request_id) return;
  if (last_resend_ && seconds_since(*last_resend_) <= kResendIntervalS) return;
  spdlog::info("autopilot lacks request {} (target {:.2f} m): re-sending it", mission_->request_id,
               mission_->target_depth_m);
  mission_->stamp_ns = dds::wall_clock_ns();
  reference_writer_.write(*mission_);
  last_resend_ = Clock::now();
}

void WatchdogNode::on_state(const dive_VehicleState& s, bool nominal) {
  if (dds::get_string(s.vehicle_id) != common_.vehicle_id) return;
  if (last_state_ && s.sim_time_s <= last_state_->sim_time_s) return;  // republished step
  const double dt = last_state_ ? s.sim_time_s - last_state_->sim_time_s : 0.0;
  last_state_at_ = Clock::now();
  if (!node::finite(s)) {
    last_state_ = s;
    return;
  }
  const auto ps = node::plant_state_from(s);
  const double rate_ft = s.depth_rate_mps * node::kFtPerM;
  if (!target_ft_) target_ft_ = ps.depth_ft;
  if (!last_state_) backup_.track_from(ps, rate_ft);  // first sample: the backup holds where the vehicle is
  // Backup: slaved to the vehicle while the autopilot drives, so a take-over starts from here.
  if (nominal) backup_.track_from(ps, rate_ft);
  const auto u = backup_.update(ps, *target_ft_, dt);
  // Reference-model envelope on the autopilot's own reference h_r.
  if (nominal && last_status_ && dt > 0.0) {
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
    standby_writer_.write(cmd_);
  } else {
    override_writer_.write(cmd_);
    override_registered_ = true;
  }
  last_state_ = s;
}

sv::SupervisorInputs WatchdogNode::inputs(bool operator_resume) const {
  sv::SupervisorInputs in;
  in.state_age_s = last_state_at_ ? seconds_since(*last_state_at_) : seconds_since(started_at_);
  in.state_finite = !last_state_ || node::finite(*last_state_);
  if (last_state_) {
    in.depth_m = last_state_->depth_m;
    in.pitch_rad = last_state_->pitch_rad;
    in.depth_rate_mps = last_state_->depth_rate_mps;
  }
  in.autopilot_alive = status_reader_.liveliness_changed().alive_count > 0;
  in.status_age_s = last_status_at_ ? seconds_since(*last_status_at_) : seconds_since(started_at_);  // none yet
  if (last_status_) {
    in.autopilot_finite = last_status_->healthy;
    in.prediction_error_norm = last_status_->prediction_error_norm;
    in.at_projection_bound = last_status_->at_projection_bound;
    // Saturation only counts while the law drives; while tracking the backup its flags are the backup's.
    in.bow_saturated = last_status_->in_control && last_status_->bow_saturated;
    in.stern_saturated = last_status_->in_control && last_status_->stern_saturated;
    if (last_state_)
      in.command_gap_rad = std::max(std::abs(last_status_->bow_command_rad - last_state_->bow_applied_rad),
                                    std::abs(last_status_->stern_command_rad - last_state_->stern_applied_rad));
  }
  in.model_tracking_error_m = envelope_error_m_;
  in.operator_resume = operator_resume;
  return in;
}

// Every transition is published once (transient-local: late joiners get the current mode) and logged once.
void WatchdogNode::publish(const sv::SupervisorDecision& decision) {
  spdlog::warn("mode {} ({}): {}", sv::to_string(decision.mode), sv::to_string(decision.reason), decision.detail);
  if (decision.mode == sv::Mode::Nominal && override_registered_) {
    override_writer_.unregister_instance(cmd_);  // hand the planes back to the autopilot's writer
    override_registered_ = false;
  }
  event_.mode = to_wire(decision.mode);
  event_.reason = static_cast<dive_Reason>(decision.reason);
  event_.since_ns = dds::wall_clock_ns();
  event_.stamp_ns = event_.since_ns;
  event_.seq = ++event_seq_;
  dds::set_string_truncated(event_.detail, decision.detail);
  event_writer_.write(event_);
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
  override_writer_.write(cmd_);
  override_registered_ = true;
}

}  // namespace dive::watchdog
