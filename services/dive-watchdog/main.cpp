// dive-watchdog: supervises the autopilot and arbitrates the planes.
// - Always runs the fixed-gain backup (LQR) on every vehicle state. In NOMINAL it publishes it on a
//   standby writer (ownership strength below the autopilot's), so if the autopilot's writer dies the
//   plant falls to the backup by DDS exclusive ownership even before the watchdog notices.
// - In BACKUP/SAFE it publishes on an override writer stronger than the autopilot: a live but
//   diverging or restarted autopilot cannot drive until the supervisor hands the planes back.
// - The decision logic is the pure supervision::Supervisor, fed with DDS statuses and sample ages.
#include <spdlog/spdlog.h>

#include <chrono>
#include <numbers>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "control/backup_controller.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "supervision/reference_model.hpp"
#include "supervision/supervisor.hpp"

namespace {
using Clock = std::chrono::steady_clock;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
namespace sv = dive::supervision;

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

int main(int argc, char** argv) {
  CLI::App app{"dive-watchdog: supervisor and backup controller for the dive-plane autopilot"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);

  try {
    const auto sim_cfg = dive::config::load_sim_config(common.config_dir);
    const auto svc = dive::node::load_service_config(common.config_dir);
    const auto wd = dive::config::load_watchdog_config(common.config_dir);
    const dive::model::DivePlaneModel nominal(sim_cfg.plant);
    dive::control::BackupController backup(wd.backup, nominal);
    sv::Supervisor supervisor(wd.supervisor);
    sv::ReferenceModelResponse model(sim_cfg.autopilot.omega1_radps, sim_cfg.autopilot.zeta1);
    const dive::model::PlaneAngles safe{svc.plant.safe_bow_deg * kRadPerDeg, svc.plant.safe_stern_deg * kRadPerDeg};

    namespace dds = dive::dds;
    const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
    dds::Participant participant(common.domain);
    auto state_topic = dds::make_topic<dive_VehicleState>(participant, qos);
    auto command_topic = dds::make_topic<dive_HydroplaneCommand>(participant, qos);
    auto reference_topic = dds::make_topic<dive_DepthReference>(participant, qos);
    auto status_topic = dds::make_topic<dive_AutopilotStatus>(participant, qos);
    auto event_topic = dds::make_topic<dive_SupervisorEvent>(participant, qos);
    auto request_topic = dds::make_topic<dive_OperatorRequest>(participant, qos);
    dds::Reader<dive_VehicleState> state_reader(participant, state_topic, dds::profile_for<dive_VehicleState>(qos));
    dds::Reader<dive_AutopilotStatus> status_reader(participant, status_topic, dds::profile_for<dive_AutopilotStatus>(qos));
    dds::Reader<dive_DepthReference> reference_reader(participant, reference_topic,
                                                     dds::profile_for<dive_DepthReference>(qos));
    dds::Reader<dive_OperatorRequest> request_reader(participant, request_topic,
                                                    dds::profile_for<dive_OperatorRequest>(qos));
    dds::Writer<dive_HydroplaneCommand> standby(participant, command_topic, dds::find_profile(qos, "command_backup"));
    dds::Writer<dive_HydroplaneCommand> override_writer(participant, command_topic,
                                                       dds::find_profile(qos, "command_override"));
    // Holds the mission: a restarted autopilot that missed the operator's request gets it again from here.
    dds::Writer<dive_DepthReference> reference_writer(participant, reference_topic,
                                                     dds::profile_for<dive_DepthReference>(qos));
    dds::Writer<dive_SupervisorEvent> event_writer(participant, event_topic, dds::profile_for<dive_SupervisorEvent>(qos));
    dds::WaitSet waitset(participant);
    dds::ReadCondition state_ready(state_reader), status_ready(status_reader), reference_ready(reference_reader),
        request_ready(request_reader);
    for (const dds::Entity* e : {static_cast<const dds::Entity*>(&state_ready), static_cast<const dds::Entity*>(&status_ready),
                                 static_cast<const dds::Entity*>(&reference_ready), static_cast<const dds::Entity*>(&request_ready)})
      waitset.attach(*e);
    dds::ShutdownSignal shutdown(waitset);
    spdlog::info("dive-watchdog: vehicle '{}' domain {}, recovery {} s, status deadline {} s", common.vehicle_id,
                 common.domain, wd.supervisor.recovery_s, wd.supervisor.status_deadline_s);

    const auto t_start = Clock::now();
    auto seconds_since = [&](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    std::optional<Clock::time_point> last_state_at, last_status_at;
    std::optional<dive_VehicleState> last_state;
    std::optional<dive_AutopilotStatus> last_status;
    std::optional<double> target_ft;
    std::optional<dive_DepthReference> mission;
    std::optional<Clock::time_point> last_resend;
    double model_error_m = 0.0;
    dive_HydroplaneCommand cmd{};
    dds::set_string(cmd.vehicle_id, common.vehicle_id);
    dds::set_string(cmd.source_id, "backup");
    dive_SupervisorEvent event{};
    dds::set_string(event.vehicle_id, common.vehicle_id);
    std::uint64_t cmd_seq = 0, event_seq = 0;
    bool override_registered = false;
    double last_debug_s = -1.0;
    // Every transition is published once (transient-local: late joiners get the current mode) and logged once.
    auto publish = [&](const sv::SupervisorDecision& decision) {
      spdlog::warn("mode {} ({}): {}", sv::to_string(decision.mode), sv::to_string(decision.reason), decision.detail);
      if (decision.mode == sv::Mode::Nominal && override_registered) {
        override_writer.unregister_instance(cmd);  // hand the planes back to the autopilot's writer
        override_registered = false;
      }
      event.mode = to_wire(decision.mode);
      event.reason = static_cast<dive_Reason>(decision.reason);
      event.since_ns = dds::wall_clock_ns();
      event.stamp_ns = event.since_ns;
      event.seq = ++event_seq;
      dds::set_string_truncated(event.detail, decision.detail);
      event_writer.write(event);
    };
    publish(supervisor.decision());

    while (!shutdown.requested()) {
      waitset.wait(std::chrono::milliseconds(20));
      // Hold and recovery timers run on the vehicle's (simulated) time, so lockstep soaks and time-
      // multiplied runs judge the dynamics as in real time; sample ages (deadlines) are wall time.
      const double now = last_state ? last_state->sim_time_s : 0.0;
      bool resume = false;
      for (const auto& r : request_reader.take())
        if (dds::get_string(r.vehicle_id) == common.vehicle_id && r.kind == dive_OPERATOR_RESUME) resume = true;
      for (const auto& r : reference_reader.take())
        if (dds::get_string(r.vehicle_id) == common.vehicle_id && std::isfinite(r.target_depth_m) &&
            r.target_depth_m >= svc.autopilot.min_depth_m && r.target_depth_m <= svc.autopilot.max_depth_m) {
          target_ft = r.target_depth_m * dive::node::kFtPerM;
          mission = r;
        }
      // The operator's request can reach the autopilot and not the watchdog (divectl exits once the
      // autopilot acknowledged, possibly before the watchdog's reader matched): adopt the mission
      // from the autopilot's acknowledgement, so a later restart gets the target now flown.
      if (last_status && last_status->reference_request_id > (mission ? mission->request_id : 0) &&
          std::isfinite(last_status->target_depth_m)) {
        dive_DepthReference adopted{};
        dds::set_string(adopted.vehicle_id, common.vehicle_id);
        adopted.request_id = last_status->reference_request_id;
        adopted.target_depth_m = last_status->target_depth_m;
        target_ft = adopted.target_depth_m * dive::node::kFtPerM;
        mission = adopted;
        spdlog::info("mission from the autopilot's acknowledgement: request {} (target {:.2f} m)", adopted.request_id,
                     adopted.target_depth_m);
      }
      // Request ids are creation times (divectl stamps them), so "older than the mission" is a plain
      // comparison; a newer id means the autopilot already has a request the watchdog has yet to see.
      if (mission && last_status && last_status->reference_request_id < mission->request_id &&
          (!last_resend || seconds_since(*last_resend) > 1.0)) {
        spdlog::info("autopilot lacks request {} (target {:.2f} m): re-sending it", mission->request_id,
                     mission->target_depth_m);
        mission->stamp_ns = dds::wall_clock_ns();
        reference_writer.write(*mission);
        last_resend = Clock::now();
      }
      for (const auto& s : status_reader.take())
        if (dds::get_string(s.vehicle_id) == common.vehicle_id) {
          last_status = s;
          last_status_at = Clock::now();
        }
      const bool nominal = supervisor.mode() == sv::Mode::Nominal;
      for (const auto& s : state_reader.take()) {
        if (dds::get_string(s.vehicle_id) != common.vehicle_id) continue;
        if (last_state && s.sim_time_s <= last_state->sim_time_s) continue;  // republished step
        const double dt = last_state ? s.sim_time_s - last_state->sim_time_s : 0.0;
        last_state_at = Clock::now();
        if (!dive::node::finite(s)) {
          last_state = s;
          continue;
        }
        const auto ps = dive::node::plant_state_from(s);
        const double rate_ft = s.depth_rate_mps * dive::node::kFtPerM;
        if (!target_ft) target_ft = ps.depth_ft;
        if (!last_state) backup.track_from(ps, rate_ft);  // first sample: the backup holds where the vehicle is
        // Backup: slaved to the vehicle while the autopilot drives, so a take-over starts from here.
        if (nominal) backup.track_from(ps, rate_ft);
        const auto u = backup.update(ps, *target_ft, dt);
        // Reference-model envelope on the autopilot's own reference h_r.
        if (nominal && last_status && dt > 0.0) {
          model.step(last_status->reference_depth_m, dt);
          model_error_m = s.depth_m - model.depth();
        } else {
          model.reset(s.depth_m, s.depth_rate_mps);
          model_error_m = 0.0;
        }
        const auto planes = supervisor.mode() == sv::Mode::Safe ? safe : u;
        cmd.step = s.step;
        cmd.bow_rad = planes.bow_rad;
        cmd.stern_rad = planes.stern_rad;
        cmd.seq = ++cmd_seq;
        cmd.stamp_ns = dds::wall_clock_ns();
        dds::set_string(cmd.source_id, supervisor.mode() == sv::Mode::Safe ? "safe" : "backup");
        if (nominal) standby.write(cmd);
        else {
          override_writer.write(cmd);
          override_registered = true;
        }
        last_state = s;
      }

      sv::SupervisorInputs in;
      in.state_age_s = last_state_at ? seconds_since(*last_state_at) : seconds_since(t_start);
      in.state_finite = !last_state || dive::node::finite(*last_state);
      if (last_state) {
        in.depth_m = last_state->depth_m;
        in.pitch_rad = last_state->pitch_rad;
        in.depth_rate_mps = last_state->depth_rate_mps;
      }
      in.autopilot_alive = status_reader.liveliness_changed().alive_count > 0;
      in.status_age_s = last_status_at ? seconds_since(*last_status_at) : seconds_since(t_start);  // none yet
      if (last_status) {
        in.autopilot_finite = last_status->healthy;
        in.prediction_error_norm = last_status->prediction_error_norm;
        in.at_projection_bound = last_status->at_projection_bound;
        // Saturation only counts while the law drives; while tracking the backup its flags are the backup's.
        in.bow_saturated = last_status->in_control && last_status->bow_saturated;
        in.stern_saturated = last_status->in_control && last_status->stern_saturated;
        if (last_state)
          in.command_gap_rad = std::max(std::abs(last_status->bow_command_rad - last_state->bow_applied_rad),
                                        std::abs(last_status->stern_command_rad - last_state->stern_applied_rad));
      }
      in.model_tracking_error_m = model_error_m;
      in.operator_resume = resume;
      const auto decision = supervisor.update(now, in);
      if (spdlog::should_log(spdlog::level::debug) && std::abs(now - last_debug_s) >= 1.0) {
        last_debug_s = now;
        spdlog::debug("inputs: alive {} status_age {:.3f} finite {} pred {:.4f} bound 0x{:x} sat {}/{} model_err {:.3f} gap {:.4f}",
                      in.autopilot_alive, in.status_age_s, in.autopilot_finite, in.prediction_error_norm,
                      in.at_projection_bound, in.bow_saturated, in.stern_saturated, in.model_tracking_error_m,
                      in.command_gap_rad);
      }
      if (!decision.changed) continue;
      publish(decision);
      if (decision.mode != sv::Mode::Nominal && cmd_seq > 0) {
        // Take the planes now with the last computed command rather than at the next state sample.
        if (decision.mode == sv::Mode::Safe) {
          cmd.bow_rad = safe.bow_rad;
          cmd.stern_rad = safe.stern_rad;
          dds::set_string(cmd.source_id, "safe");
        }
        cmd.seq = ++cmd_seq;
        cmd.stamp_ns = dds::wall_clock_ns();
        override_writer.write(cmd);
        override_registered = true;
      }
    }
    spdlog::info("dive-watchdog: stopped in mode {}", sv::to_string(supervisor.mode()));
  } catch (const dive::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-watchdog: {}", e.what());
    return 1;
  }
  return 0;
}
