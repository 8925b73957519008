#include "plant_node.hpp"

#include <spdlog/spdlog.h>

#include <thread>

#include "dds/strings.hpp"
#include "model/units.hpp"

namespace dive::plant {

using model::kRadPerDeg;

model::WorldParams world_params(const sim::SimConfig& sim_cfg, const node::PlantServiceParams& svc,
                                const config::EnvironmentConfig& environment) {
  return {sim_cfg.plant, sim_cfg.disturbance, environment.gusts, environment.sensor,
          svc.initial_depth_m * node::kFtPerM};
}

PlantNode::PlantNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg,
                     const node::PlantServiceParams& svc, const config::EnvironmentConfig& environment)
    : common_(common),
      svc_(svc),
      lockstep_(svc.mode == "lockstep"),
      dt_s_(1.0 / svc.rate_hz),
      speed_ftps_(sim_cfg.plant.speed_ftps),
      world_(world_params(sim_cfg, svc, environment)),
      safe_{svc.safe_bow_deg * kRadPerDeg, svc.safe_stern_deg * kRadPerDeg},
      command_(safe_),
      qos_(dds::load_qos_profiles(common.config_dir + "/qos.yaml")),
      link_(node::make_participant(common), qos_),
      status_topic_(dds::make_topic<dive_PlantStatus>(link_.participant, qos_)),
      status_writer_(link_.participant, status_topic_, dds::profile_for<dive_PlantStatus>(qos_)),
      heartbeat_(node::make_heartbeat(common)),
      waitset_(link_.participant),
      command_ready_(link_.command_reader),
      shutdown_(waitset_),
      gate_(link_.command_reader.handle(), node::command_writer_strengths(qos_)),
      timeout_(svc.command_timeout_s),
      status_period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(svc.status_period_s))) {
  waitset_.attach(command_ready_);
  dds::set_string(out_.vehicle_id, common.vehicle_id);
  dds::set_string(status_.vehicle_id, common.vehicle_id);
  status_.lockstep = lockstep_;
  status_.rate_hz = svc.rate_hz;
  status_.time_multiplier = lockstep_ ? 1.0 : svc.time_multiplier;
  spdlog::info("dive-plant: vehicle '{}' domain {} mode {} at {} Hz (dt {} s), disturbance {}x, {} gust steps, "
               "sensor dropout probability {}",
               common.vehicle_id, common.domain, svc.mode, svc.rate_hz, dt_s_, sim_cfg.disturbance.scale,
               environment.gusts.size(), environment.sensor.dropout_probability);
}

double PlantNode::monotonic_s() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

// (Re)sends `out_` with a fresh sequence number and stamp. A reader that stops acknowledging (a
// SIGSTOPped or half-dead peer) can make a reliable write time out; the vehicle keeps running and the
// missed sample shows as a sequence gap downstream. Any other write error is counted the same way: a
// plant that stops is worse than a gap.
void PlantNode::send() {
  out_.seq = ++seq_;
  out_.stamp_ns = dds::wall_clock_ns();
  const auto written = link_.state_writer.try_write(out_);
  if (written) {
    ++states_published_;
    heartbeat_.beat();  // only a plant that publishes is healthy
  } else if (written.timed_out()) {
    if (++write_timeouts_ == 1 || write_timeouts_ % 100 == 0)
      spdlog::warn("state write timed out at step {} (a reader is not acknowledging), {} so far", world_.steps(),
                   write_timeouts_);
  } else if (++write_errors_ == 1 || write_errors_ % 100 == 0) {
    spdlog::error("{} at step {}, {} write errors so far", written.message(link_.state_writer.topic_name()),
                  world_.steps(), write_errors_);
  }
}

// Returns false when the sensor model dropped this sample.
bool PlantNode::publish() {
  const auto measured = world_.measure();
  if (!measured) return false;
  node::fill_vehicle_state(out_, *measured, world_.applied(), speed_ftps_);
  out_.step = world_.steps();
  out_.sim_time_s = sim_time_s();
  send();
  lockstep_gate_.published(out_.step);
  return true;
}

void PlantNode::publish_status() {
  status_.seq = ++status_seq_;
  status_.stamp_ns = dds::wall_clock_ns();
  status_.step = world_.steps();
  status_.sim_time_s = sim_time_s();
  status_.overruns = overruns_;
  status_.commands_applied = applied_;
  status_.commands_rejected = rejected_;
  status_.command_timeouts = timeout_.timeouts();
  status_.command_timed_out = timeout_.timed_out();
  status_.state_write_timeouts = write_timeouts_;
  status_.state_write_errors = write_errors_;
  status_.states_published = states_published_;
  status_.sensor_dropped = world_.sensor_dropped();
  if (const auto w = status_writer_.try_write(status_);
      !w && (++status_write_failures_ == 1 || status_write_failures_ % 100 == 0))
    spdlog::warn("{}: {} plant status writes failed so far", w.message(status_writer_.topic_name()),
                 status_write_failures_);
  next_status_ = Clock::now() + status_period_;
}

void PlantNode::status_due() {
  if (Clock::now() >= next_status_) publish_status();
}

// Takes every pending command; each one allowed and valid becomes the command (and may answer the
// awaited lockstep step).
void PlantNode::take_commands() {
  if (link_.command_reader.try_take_samples(batch_) < 0 && (++take_errors_ == 1 || take_errors_ % 100 == 0))
    spdlog::error("taking commands failed, {} times so far", take_errors_);
  for (const auto& sample : batch_) {
    if (!sample.info.valid_data) continue;
    const auto& c = sample.data;
    if (const auto verdict = gate_.judge(sample.info.publication_handle); !verdict.allowed) {
      ++foreign_;
      status_.commands_foreign = foreign_;
      status_.foreign_command_writers = gate_.refused_writers();
      if (verdict.first_sample || foreign_ % 1000 == 0)
        spdlog::warn("refused command from writer {:#x} with ownership strength {} (not a configured one; "
                     "claims source '{}'), {} refused so far",
                     sample.info.publication_handle, verdict.strength ? std::to_string(*verdict.strength) : "unknown",
                     node::sanitized(c.source_id), foreign_);
      continue;
    }
    if (!node::finite(c)) {
      ++rejected_;
      spdlog::warn("rejected non-finite command from '{}' (seq {}), {} so far", node::sanitized(c.source_id), c.seq,
                   rejected_);
      continue;
    }
    if (const auto why = node::invalid_reason(c); !why.empty()) {
      ++rejected_;
      if (rejected_ == 1 || rejected_ % 100 == 0)
        spdlog::warn("rejected command (seq {}): {}, {} so far", c.seq, why, rejected_);
      continue;
    }
    if (dds::get_string(c.vehicle_id) != common_.vehicle_id) continue;
    apply_command(c);
  }
}

void PlantNode::apply_command(const dive_HydroplaneCommand& c) {
  command_ = {c.bow_rad, c.stern_rad};
  ++applied_;
  const std::string src = dds::get_string(c.source_id);
  if (const auto change = source_.observe(src)) {
    const auto changed_ns = dds::wall_clock_ns();
    spdlog::info("command source '{}' -> '{}' at step {} (wall {} ns)", change->previous, change->current,
                 world_.steps(), changed_ns);
    dds::set_string_truncated(status_.previous_command_source, change->previous);
    dds::set_string_truncated(status_.command_source, change->current);
    status_.command_source_changes = source_.changes();
    status_.source_changed_ns = changed_ns;
    status_.source_changed_step = world_.steps();
    publish_status();  // at once: take-over latency is measured from this stamp
  }
  if (timeout_.on_command(monotonic_s())) spdlog::info("commands from '{}' resumed", src);
  lockstep_gate_.on_command(c.step);
}

void PlantNode::apply_timeout() {
  const double now_s = monotonic_s();
  if (timeout_.check(now_s))
    spdlog::warn("no valid command for {:.3f} s: planes to safe angles", timeout_.age_s(now_s));
  if (timeout_.timed_out()) command_ = safe_;
}

// Lockstep: waits for the command answering the published step, republishing the state for late
// joiners on every wake without it. False when shut down first.
bool PlantNode::wait_for_answer() {
  const auto resend = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(svc_.lockstep_resend_s));
  take_commands();
  while (!lockstep_gate_.answered() && !shutdown_.requested()) {
    waitset_.wait(resend);
    take_commands();
    if (!lockstep_gate_.answered()) send();
    status_due();
  }
  return lockstep_gate_.answered();
}

void PlantNode::run(std::uint64_t max_steps) {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt_s_ / svc_.time_multiplier));
  auto next = Clock::now() + period;
  bool published = publish();
  while (!shutdown_.requested() && !(max_steps > 0 && world_.steps() >= max_steps)) {
    if (lockstep_ && published) {
      if (!wait_for_answer()) break;
    } else if (!lockstep_) {
      std::this_thread::sleep_until(next);  // absolute deadline: no drift
      next += period;
      if (Clock::now() > next) {  // overran a whole period: count it, do not try to catch up
        ++overruns_;
        next = Clock::now() + period;
      }
      take_commands();
      apply_timeout();
    }
    world_.step(command_, dt_s_);
    published = publish();
    status_due();
  }
  publish_status();  // the final counters, for a recorder still running (the soak stops it last)
  status_writer_.wait_for_acks(std::chrono::milliseconds(500));
  spdlog::info("dive-plant: stopped after {} steps ({:.1f} s simulated), {} overruns, {} rejected commands, "
               "{} command timeouts, {} state write timeouts, {} state write errors, {} samples dropped by the sensor "
               "model, {} commands applied, {} command source changes, {} commands refused from {} foreign writers",
               world_.steps(), sim_time_s(), overruns_, rejected_, timeout_.timeouts(), write_timeouts_, write_errors_,
               world_.sensor_dropped(), applied_, source_.changes(), foreign_, gate_.refused_writers());
}

}  // namespace dive::plant
