// dive-autopilot: the L1 adaptive law on DDS. On every vehicle state: dt from the state's sim time
// (clamped policy: first sample initialises, dt outside [min_dt, max_dt] skipped), command generator
// toward the last valid reference, L1 update, publish the command (answering the state's step) and status.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "config/config_loader.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
#include "model/units.hpp"
#include "node/wire.hpp"
#include "reference_gate.hpp"
#include "sim/closed_loop.hpp"

namespace {
using dive::model::kRadPerDeg;
}

int main(int argc, char** argv) {
  CLI::App app{"dive-autopilot: L1 adaptive dive-plane autopilot on DDS"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  std::string source_id = "l1";
  app.add_option("--source-id", source_id, "Source id stamped on commands")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);

  try {
    const auto sim_cfg = dive::config::load_sim_config(common.config_dir);
    const auto svc = dive::node::load_service_config(common.config_dir).autopilot;
    const dive::model::DivePlaneModel plant_model(sim_cfg.plant);
    dive::control::L1Autopilot law(sim_cfg.autopilot,
                                   dive::sim::design_input_matrix(plant_model, sim_cfg.scenario.uncertainty_au));
    dive::control::CommandGenerator generator(sim_cfg.command);
    dive::control::MeasurementFilter measurement_filter(sim_cfg.measurement_filter);
    const double speed = sim_cfg.plant.speed_ftps;

    namespace dds = dive::dds;
    const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
    dds::Participant participant(common.domain);
    auto state_topic = dds::make_topic<dive_VehicleState>(participant, qos);
    auto command_topic = dds::make_topic<dive_HydroplaneCommand>(participant, qos);
    auto reference_topic = dds::make_topic<dive_DepthReference>(participant, qos);
    auto status_topic = dds::make_topic<dive_AutopilotStatus>(participant, qos);
    auto mode_topic = dds::make_topic<dive_SupervisorEvent>(participant, qos);
    dds::Reader<dive_SupervisorEvent> mode_reader(participant, mode_topic, dds::profile_for<dive_SupervisorEvent>(qos));
    dds::Reader<dive_VehicleState> state_reader(participant, state_topic, dds::profile_for<dive_VehicleState>(qos));
    dds::Reader<dive_DepthReference> reference_reader(participant, reference_topic,
                                                     dds::profile_for<dive_DepthReference>(qos));
    dds::Writer<dive_HydroplaneCommand> command_writer(participant, command_topic,
                                                      dds::profile_for<dive_HydroplaneCommand>(qos));
    dds::Writer<dive_AutopilotStatus> status_writer(participant, status_topic,
                                                   dds::profile_for<dive_AutopilotStatus>(qos));
    dds::WaitSet waitset(participant);
    dds::ReadCondition state_ready(state_reader), reference_ready(reference_reader);
    waitset.attach(state_ready);
    waitset.attach(reference_ready);
    dds::ShutdownSignal shutdown(waitset);
    spdlog::info("dive-autopilot: vehicle '{}' domain {}, au {}, Gamma {}, sub-step {} s", common.vehicle_id,
                 common.domain, sim_cfg.scenario.uncertainty_au, sim_cfg.autopilot.gamma,
                 sim_cfg.autopilot.max_substep_s);

    std::optional<double> target_ft;  // none until the first state: then hold the current depth
    // While the watchdog's backup drives (mode != NOMINAL) the law tracks the applied planes and the
    // generator the vehicle's depth, so that handing the planes back is bumpless.
    bool in_control = true;
    std::optional<double> last_sim_time;
    std::uint32_t rejected = 0;
    std::uint64_t last_request_id = 0, rejected_request_id = 0;
    std::string last_reject;
    std::uint64_t command_seq = 0, status_seq = 0;
    dive_HydroplaneCommand cmd{};
    dds::set_string(cmd.vehicle_id, common.vehicle_id);
    dds::set_string(cmd.source_id, source_id);
    dive_AutopilotStatus st{};
    dds::set_string(st.vehicle_id, common.vehicle_id);

    while (!shutdown.requested()) {
      waitset.wait(std::chrono::milliseconds(500));
      for (const auto& r : reference_reader.take()) {
        if (dds::get_string(r.vehicle_id) != common.vehicle_id) continue;
        const auto verdict = dive::autopilot::check_reference(r.target_depth_m, r.command_omega_radps, r.stamp_ns,
                                                              dds::wall_clock_ns(), svc);
        if (!verdict.accepted) {
          ++rejected;
          last_reject = verdict.reason;
          rejected_request_id = r.request_id;
          spdlog::warn("rejected reference request {}: {}", r.request_id, verdict.reason);
          continue;
        }
        target_ft = r.target_depth_m * dive::node::kFtPerM;
        last_request_id = r.request_id;
        spdlog::info("reference request {}: target {:.2f} m ({:.2f} ft)", r.request_id, r.target_depth_m, *target_ft);
      }
      for (const auto& e : mode_reader.take()) {
        if (dds::get_string(e.vehicle_id) != common.vehicle_id) continue;
        const bool nominal = e.mode == dive_MODE_NOMINAL;
        if (nominal != in_control) spdlog::info("supervisor mode {}: law {}", static_cast<int>(e.mode),
                                                nominal ? "drives the planes" : "tracks the backup");
        in_control = nominal;
      }
      for (const auto& s : state_reader.take()) {
        if (dds::get_string(s.vehicle_id) != common.vehicle_id) continue;
        if (!dive::node::finite(s)) {
          spdlog::warn("non-finite vehicle state (step {}) ignored", s.step);
          continue;
        }
        const auto measured = dive::sim::controller_state(dive::node::plant_state_from(s), speed);
        // Vehicle time since the last new state: 0 for the first, negative for an out-of-order one.
        const double dt = last_sim_time ? s.sim_time_s - *last_sim_time : 0.0;
        const dive::control::Vector4 x = measurement_filter.update(measured, std::clamp(dt, 0.0, svc.max_dt_s));
        if (!last_sim_time) {  // first sample: initialise predictor and generator at the measured state
          law.reset(x);
          law.set_command(dive::control::Vector2(s.bow_applied_rad, s.stern_applied_rad) / kRadPerDeg);
          generator.reset(x(0));
          if (!target_ft) target_ft = x(0);
        } else {
          if (dt < svc.min_dt_s || dt > svc.max_dt_s) {
            // Republished or out-of-order state (lockstep resend): answer it with the held command.
            if (dt != 0.0) spdlog::debug("state step {}: dt {} s outside policy, held command", s.step, dt);
          } else {
            if (!in_control) {
              law.set_command(dive::control::Vector2(s.bow_applied_rad, s.stern_applied_rad) / kRadPerDeg);
              // h_r = h + 2 zeta h'/omega makes the reference model ask for no acceleration at the
              // vehicle's current motion, so the law agrees with the planes it is handed.
              const auto& ap = sim_cfg.autopilot;
              generator.reset(x(0) + 2.0 * ap.zeta1 * x(2) / ap.omega1_radps, x(2));
            }
            const double hr = generator.reference();
            law.update(x, dive::control::Vector2(hr, 0.0), dt);
            generator.step(*target_ft, dt);
          }
        }
        if (!last_sim_time || s.sim_time_s > *last_sim_time) last_sim_time = s.sim_time_s;
        const auto& ls = law.status();
        cmd.step = s.step;
        cmd.bow_rad = ls.command_deg(0) * kRadPerDeg;
        cmd.stern_rad = ls.command_deg(1) * kRadPerDeg;
        cmd.seq = ++command_seq;
        cmd.stamp_ns = dds::wall_clock_ns();
        command_writer.write(cmd);

        st.step = s.step;
        st.seq = ++status_seq;
        st.stamp_ns = cmd.stamp_ns;
        for (int i = 0; i < 2; ++i) {
          st.omega_hat[i] = ls.omega_hat(i);
          st.mu_hat[i] = ls.mu_hat(i);
          st.sigma_hat[i] = ls.sigma_hat(i);
        }
        st.prediction_error_norm = ls.prediction_error_norm;
        st.reference_depth_m = generator.reference() * dive::node::kMPerFt;
        st.tracking_error_m = s.depth_m - st.reference_depth_m;
        st.at_projection_bound = 0;
        for (int i = 0; i < 6; ++i)
          if (ls.at_bound[i]) st.at_projection_bound |= static_cast<std::uint8_t>(1u << i);
        st.bow_saturated = ls.bow_saturated;
        st.stern_saturated = ls.stern_saturated;
        st.reference_rejected_count = rejected;
        dds::set_string_truncated(st.last_reject_reason, last_reject);
        st.healthy = ls.finite;
        st.bow_command_rad = cmd.bow_rad;
        st.stern_command_rad = cmd.stern_rad;
        st.in_control = in_control;
        st.reference_request_id = last_request_id;
        st.target_depth_m = target_ft ? *target_ft * dive::node::kMPerFt : 0.0;
        st.rejected_request_id = rejected_request_id;
        status_writer.write(st);
      }
    }
    spdlog::info("dive-autopilot: stopped ({} references rejected)", rejected);
  } catch (const dive::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-autopilot: {}", e.what());
    return 1;
  }
  return 0;
}
