#include "autopilot_node.hpp"

#include <spdlog/spdlog.h>

#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/mission.hpp"
#include "reference_gate.hpp"
#include "sim/closed_loop.hpp"

namespace dive::autopilot {

using model::kRadPerDeg;

control::DepthAutopilot make_depth_autopilot(const sim::SimConfig& sim_cfg, const node::AutopilotServiceParams& svc) {
  const model::DivePlaneModel plant_model(sim_cfg.plant);
  return control::DepthAutopilot(
      sim::depth_autopilot_params(sim_cfg, {.min_dt_s = svc.min_dt_s, .max_dt_s = svc.max_dt_s}),
      sim::design_input_matrix(plant_model, sim_cfg.scenario.uncertainty_au));
}

AutopilotNode::AutopilotNode(const node::CommonOptions& common, const std::string& source_id,
                             const sim::SimConfig& sim_cfg, const node::AutopilotServiceParams& svc)
    : common_(common),
      svc_(svc),
      autopilot_(make_depth_autopilot(sim_cfg, svc)),
      wire_limits_{sim_cfg.plant.plane_limit_deg * kRadPerDeg},
      dds_(common),
      mode_reader_(dds_.reader(dds_.event)),
      state_reader_(dds_.reader(dds_.state)),
      reference_reader_(dds_.reader(dds_.reference)),
      command_writer_(dds_.writer(dds_.command)),
      status_writer_(dds_.writer(dds_.status)),
      waitset_(dds_.participant),
      state_ready_(state_reader_),
      reference_ready_(reference_reader_),
      shutdown_(waitset_),
      heartbeat_(node::make_heartbeat(common)) {
  waitset_.attach(state_ready_);
  waitset_.attach(reference_ready_);
  dds::set_string(cmd_.vehicle_id, common.vehicle_id);
  dds::set_string(cmd_.source_id, source_id);
  dds::set_string(st_.vehicle_id, common.vehicle_id);
  spdlog::info("dive-autopilot: vehicle '{}' domain {}, au {}, Gamma {}, sub-step {} s", common.vehicle_id,
               common.domain, sim_cfg.scenario.uncertainty_au, sim_cfg.autopilot.gamma, sim_cfg.autopilot.max_substep_s);
}

void AutopilotNode::run() {
  while (!shutdown_.requested()) {
    waitset_.wait(std::chrono::milliseconds(500));
    take_references();
    take_mode();
    for (const auto& s : state_reader_.take_counting(take_errors_)) on_state(s);
  }
  spdlog::info("dive-autopilot: stopped ({} references rejected, {} write failures, {} take errors)", rejected_,
               write_failures_, take_errors_);
}

// Wire validation (node/wire.hpp): a sample failing it is dropped, counted and logged (rate-limited).
void AutopilotNode::count_invalid(const char* topic, const std::string& why) {
  if (++invalid_samples_ == 1 || invalid_samples_ % 100 == 0)
    spdlog::warn("invalid {} sample dropped: {} ({} invalid samples so far)", topic, why, invalid_samples_);
}

void AutopilotNode::count_write_failure(const dds::WriteStatus& w, const char* topic) {
  if (++write_failures_ == 1 || write_failures_ % 100 == 0)
    spdlog::warn("{} ({} write failures so far)", w.message(topic), write_failures_);
}

void AutopilotNode::take_references() {
  for (const auto& r : reference_reader_.take_counting(take_errors_)) {
    if (const auto why = node::invalid_reason(r); !why.empty()) {
      count_invalid("depth reference", why);
      ++rejected_;  // echoed like any rejected request, so a requester learns why
      last_reject_ = why;
      rejected_request_id_ = r.request_id;
      continue;
    }
    if (dds::get_string(r.vehicle_id) != common_.vehicle_id) continue;
    if (r.mission_resend) {  // the watchdog's re-send: only for an autopilot without a mission
      const double age_s = static_cast<double>(dds::wall_clock_ns() - r.stamp_ns) * 1e-9;
      if (has_mission_ || age_s > node::kMissionResendMaxAgeS) {
        spdlog::debug("mission re-send {} ignored ({})", r.request_id, has_mission_ ? "have a mission" : "stale");
        continue;
      }
    }
    const auto verdict = check_reference(r.target_depth_m, r.command_omega_radps, r.max_depth_rate_mps, r.stamp_ns,
                                         dds::wall_clock_ns(), svc_);
    if (!verdict.accepted) {
      ++rejected_;
      last_reject_ = verdict.reason;
      rejected_request_id_ = r.request_id;
      spdlog::warn("rejected reference request {}: {}", r.request_id, verdict.reason);
      continue;
    }
    // The generator runs in ft: a large step flies at the rate limit instead of asking m/s of the vehicle.
    const double target_ft = r.target_depth_m * node::kFtPerM;
    autopilot_.set_target(target_ft, effective_max_depth_rate_mps(r.max_depth_rate_mps, svc_) * node::kFtPerM);
    last_request_id_ = r.request_id;
    has_mission_ = true;
    spdlog::info("reference request {}: target {:.2f} m ({:.2f} ft)", r.request_id, r.target_depth_m, target_ft);
  }
}

void AutopilotNode::take_mode() {
  for (const auto& e : mode_reader_.take_counting(take_errors_)) {
    if (const auto why = node::invalid_reason(e); !why.empty()) {
      count_invalid("supervisor event", why);
      continue;
    }
    if (dds::get_string(e.vehicle_id) != common_.vehicle_id) continue;
    const bool tracking = e.mode != dive_MODE_NOMINAL;
    if (tracking != autopilot_.tracking_applied())
      spdlog::info("supervisor mode {}: law {}", static_cast<int>(e.mode),
                   tracking ? "tracks the backup" : "drives the planes");
    autopilot_.track_applied(tracking);
  }
}

void AutopilotNode::on_state(const dive_VehicleState& s) {
  if (dds::get_string(s.vehicle_id) != common_.vehicle_id) return;
  if (!node::finite(s)) {
    spdlog::warn("non-finite vehicle state (step {}) ignored", s.step);
    return;
  }
  if (const auto why = node::invalid_reason(s, wire_limits_); !why.empty()) {
    count_invalid("vehicle state", why);
    return;
  }
  const auto out = autopilot_.update({node::plant_state_from(s), s.sim_time_s, {s.bow_applied_rad, s.stern_applied_rad}});
  using Verdict = control::SampleClock::Verdict;
  if (out.tick.verdict == Verdict::Reset)
    spdlog::warn("vehicle time went back from {:.2f} s to {:.2f} s (plant restarted?): law re-initialised",
                 out.tick.previous_time_s, s.sim_time_s);
  else if (out.tick.verdict == Verdict::Repeat || out.tick.verdict == Verdict::Gap)
    // A repeat (a lockstep republish) or a gap: answered with the held command, nothing integrated.
    spdlog::debug("state step {}: {} ({:.3f} s after {:.3f} s), held command", s.step,
                  control::to_string(out.tick.verdict), s.sim_time_s, out.tick.previous_time_s);
  cmd_.step = s.step;
  cmd_.bow_rad = out.command.bow_rad;
  cmd_.stern_rad = out.command.stern_rad;
  cmd_.seq = ++command_seq_;
  cmd_.stamp_ns = dds::wall_clock_ns();
  if (const auto w = command_writer_.try_write(cmd_); w) heartbeat_.beat();
  else count_write_failure(w, "dive/hydroplane_command");
  publish_status(s);
}

void AutopilotNode::publish_status(const dive_VehicleState& s) {
  const auto& ls = autopilot_.law_status();
  st_.step = s.step;
  st_.seq = ++status_seq_;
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
  if (const auto w = status_writer_.try_write(st_); !w) count_write_failure(w, "dive/autopilot_status");
}

}  // namespace dive::autopilot
