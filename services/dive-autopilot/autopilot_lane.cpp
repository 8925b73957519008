#include "autopilot_lane.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "dds/strings.hpp"
#include "node/mission.hpp"
#include "reference_gate.hpp"
#include "sim/closed_loop.hpp"

namespace dive::autopilot {

control::DepthAutopilot make_depth_autopilot(const sim::SimConfig& sim_cfg, const node::AutopilotServiceParams& svc) {
  const model::DivePlaneModel plant_model(sim_cfg.plant);
  return control::DepthAutopilot(
      sim::depth_autopilot_params(sim_cfg, {.min_dt_s = svc.min_dt_s, .max_dt_s = svc.max_dt_s}),
      sim::design_input_matrix(plant_model, sim_cfg.scenario.uncertainty_au));
}

AutopilotLane::AutopilotLane(const std::string& vehicle_id, const std::string& source_id, control::DepthAutopilot law,
                             const node::AutopilotServiceParams& svc, node::WireLimits wire_limits,
                             node::StampLimits stamp_limits, bool name_in_logs)
    : vehicle_id_(vehicle_id),
      log_prefix_(name_in_logs ? "[" + vehicle_id + "] " : std::string{}),
      svc_(svc),
      autopilot_(std::move(law)),
      wire_limits_(wire_limits),
      stamp_limits_(stamp_limits) {
  dds::set_string(cmd_.vehicle_id, vehicle_id);
  dds::set_string(cmd_.source_id, source_id);
  dds::set_string(st_.vehicle_id, vehicle_id);
}

// Wire validation (node/wire.hpp): a sample failing it is dropped, counted and logged (rate-limited).
void AutopilotLane::count_invalid(const char* topic, const std::string& why) {
  if (++invalid_samples_ == 1 || invalid_samples_ % 100 == 0)
    spdlog::warn("{}invalid {} sample dropped: {} ({} invalid samples so far)", log_prefix_, topic, why,
                 invalid_samples_);
}

std::string AutopilotLane::reference_refusal(const dive_DepthReference& r, std::int64_t now_ns, SampleOrigin from) {
  if (auto why = node::invalid_reason(r); !why.empty()) return why;
  // A future stamp would otherwise pass the staleness check with a negative age.
  if (auto why = node::stamp_reason(r, now_ns, stamp_limits_); !why.empty()) return why;
  // Last: only a sound sample becomes the writer's last. A re-send the watchdog numbers among its own
  // writes moves forward like any other; a restarted watchdog or divectl is a new writer from seq 1.
  return reference_progress_.check(from.writer, from.instance, r.seq);
}

void AutopilotLane::refuse_reference(const dive_DepthReference& r, const std::string& why) {
  ++rejected_;
  last_reject_ = why;
  rejected_request_id_ = r.request_id;
  if (rejected_ == 1 || rejected_ % 100 == 0)
    spdlog::warn("{}rejected reference request {}: {} ({} rejected so far)", log_prefix_, r.request_id, why, rejected_);
}

void AutopilotLane::on_reference(const dive_DepthReference& r, std::int64_t now_ns, SampleOrigin from) {
  if (const auto why = reference_refusal(r, now_ns, from); !why.empty()) {
    count_invalid("depth reference", why);
    ++rejected_;  // echoed like any rejected request, so a requester learns why
    last_reject_ = why;
    rejected_request_id_ = r.request_id;
    return;
  }
  if (r.mission_resend) {  // the watchdog's re-send: only for an autopilot without a mission
    const double age_s = static_cast<double>(now_ns - r.stamp_ns) * 1e-9;
    if (has_mission_ || age_s > node::kMissionResendMaxAgeS) {
      spdlog::debug("{}mission re-send {} ignored ({})", log_prefix_, r.request_id,
                    has_mission_ ? "have a mission" : "stale");
      return;
    }
  }
  const auto verdict =
      check_reference(r.target_depth_m, r.command_omega_radps, r.max_depth_rate_mps, r.stamp_ns, now_ns, svc_);
  if (!verdict.accepted) {
    ++rejected_;
    last_reject_ = verdict.reason;
    rejected_request_id_ = r.request_id;
    spdlog::warn("{}rejected reference request {}: {}", log_prefix_, r.request_id, verdict.reason);
    return;
  }
  // The generator runs in ft: a large step flies at the rate limit instead of asking m/s of the vehicle.
  const double target_ft = r.target_depth_m * node::kFtPerM;
  autopilot_.set_target(target_ft, effective_max_depth_rate_mps(r.max_depth_rate_mps, svc_) * node::kFtPerM);
  last_request_id_ = r.request_id;
  has_mission_ = true;
  spdlog::info("{}reference request {}: target {:.2f} m ({:.2f} ft)", log_prefix_, r.request_id, r.target_depth_m,
               target_ft);
}

void AutopilotLane::on_mode(const dive_SupervisorEvent& e, std::int64_t now_ns, SampleOrigin from) {
  auto why = node::invalid_reason(e);
  if (why.empty()) why = node::stamp_reason(e, now_ns, stamp_limits_);
  if (why.empty()) why = event_progress_.check(from.writer, from.instance, e.seq);
  if (!why.empty()) {
    count_invalid("supervisor event", why);
    return;
  }
  const bool tracking = e.mode != dive_MODE_NOMINAL;
  if (tracking != autopilot_.tracking_applied())
    spdlog::info("{}supervisor mode {}: law {}", log_prefix_, static_cast<int>(e.mode),
                 tracking ? "tracks the backup" : "drives the planes");
  autopilot_.track_applied(tracking);
}

bool AutopilotLane::on_state(const dive_VehicleState& s, std::int64_t now_ns, SampleOrigin from) {
  if (!node::finite(s)) {
    spdlog::warn("{}non-finite vehicle state (step {}) ignored", log_prefix_, s.step);
    return false;
  }
  auto why = node::invalid_reason(s, wire_limits_);
  if (why.empty()) why = node::stamp_reason(s, now_ns, stamp_limits_);
  // The plant counts its steps itself: a lockstep republish keeps the step with a new seq (accepted), a
  // step going back from the same writer is refused. A restarted plant is a new writer (TIME_RESET below).
  if (why.empty()) why = state_progress_.check(from.writer, from.instance, s.seq, s.step);
  if (!why.empty()) {
    count_invalid("vehicle state", why);
    return false;
  }
  const auto out = autopilot_.update({node::plant_state_from(s), s.sim_time_s, {s.bow_applied_rad, s.stern_applied_rad}});
  using Verdict = control::SampleClock::Verdict;
  if (out.tick.verdict == Verdict::Reset)
    spdlog::warn("{}vehicle time went back from {:.2f} s to {:.2f} s (plant restarted?): law re-initialised",
                 log_prefix_, out.tick.previous_time_s, s.sim_time_s);
  else if (out.tick.verdict == Verdict::Repeat || out.tick.verdict == Verdict::Gap)
    // A repeat (a lockstep republish) or a gap: answered with the held command, nothing integrated.
    spdlog::debug("{}state step {}: {} ({:.3f} s after {:.3f} s), held command", log_prefix_, s.step,
                  control::to_string(out.tick.verdict), s.sim_time_s, out.tick.previous_time_s);
  cmd_.step = s.step;
  cmd_.bow_rad = out.command.bow_rad;
  cmd_.stern_rad = out.command.stern_rad;
  cmd_.seq = commands_written_ + 1;  // numbered among the commands written (command_written)
  cmd_.stamp_ns = now_ns;
  fill_status(s);
  return true;
}

void AutopilotLane::fill_status(const dive_VehicleState& s) {
  const auto& ls = autopilot_.law_status();
  st_.step = s.step;
  st_.seq = statuses_written_ + 1;
  st_.stamp_ns = cmd_.stamp_ns;
  for (int i = 0; i < 2; ++i) {
    st_.omega_hat[i] = ls.omega_hat(i);
    st_.mu_hat[i] = ls.mu_hat(i);
    st_.sigma_hat[i] = ls.sigma_hat(i);
  }
  st_.prediction_error_norm = ls.prediction_error_norm;
  st_.reference_depth_m = autopilot_.reference_ft() * node::kMPerFt;
  st_.tracking_error_m = s.depth_m - st_.reference_depth_m;
  st_.at_projection_bound = 0;
  for (int i = 0; i < 6; ++i)
    if (ls.at_bound[i]) st_.at_projection_bound |= static_cast<std::uint8_t>(1u << i);
  st_.bow_saturated = ls.bow_saturated;
  st_.stern_saturated = ls.stern_saturated;
  st_.reference_rejected_count = rejected_;
  dds::set_string_truncated(st_.last_reject_reason, last_reject_);
  st_.healthy = ls.finite;
  st_.bow_command_rad = cmd_.bow_rad;
  st_.stern_command_rad = cmd_.stern_rad;
  st_.in_control = !autopilot_.tracking_applied();
  st_.reference_request_id = last_request_id_;
  const auto& target_ft = autopilot_.target_ft();
  st_.target_depth_m = target_ft ? *target_ft * node::kMPerFt : 0.0;
  st_.rejected_request_id = rejected_request_id_;
  st_.has_mission = has_mission_;
  st_.time_reset_count = autopilot_.time_resets();
}

}  // namespace dive::autopilot
