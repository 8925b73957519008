#include "plant_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "dds/security_log.hpp"
#include "dds/strings.hpp"
#include "node/recorder_wait.hpp"

namespace dive::plant {

namespace {

std::vector<PlantLane> make_lanes(const node::CommonOptions& common, const model::WorldParams& world,
                                  const node::PlantServiceParams& svc, double speed_ftps, double command_lease_s,
                                  bool sequenced) {
  const bool fleet = common.vehicle_ids.size() > 1;
  std::vector<PlantLane> lanes;
  lanes.reserve(common.vehicle_ids.size());
  for (std::size_t i = 0; i < common.vehicle_ids.size(); ++i) {
    const auto& id = common.vehicle_ids[i];
    lanes.emplace_back(id, fleet ? "[" + id + "] " : std::string{}, lane_world(world, i), svc, speed_ftps,
                       command_lease_s, sequenced);
  }
  return lanes;
}

std::vector<std::pair<std::string, std::size_t>> index_lanes(const std::vector<PlantLane>& lanes) {
  std::vector<std::pair<std::string, std::size_t>> index;
  index.reserve(lanes.size());
  for (std::size_t i = 0; i < lanes.size(); ++i) index.emplace_back(lanes[i].vehicle_id(), i);
  std::sort(index.begin(), index.end());
  return index;
}

}  // namespace

model::WorldParams world_params(const sim::SimConfig& sim_cfg, const node::PlantServiceParams& svc,
                                const config::EnvironmentConfig& environment) {
  return {sim_cfg.plant, sim_cfg.disturbance, environment.gusts, environment.sensor,
          svc.initial_depth_m * node::kFtPerM};
}

PlantNode::PlantNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg,
                     const node::PlantServiceParams& svc, const config::EnvironmentConfig& environment,
                     const std::vector<double>& hold_at_s, const node::WireParams& wire)
    : common_(common),
      svc_(svc),
      lockstep_(svc.mode == "lockstep"),
      qos_(dds::load_qos_profiles(common.config_dir + "/qos.yaml")),
      sequenced_(lockstep_ && node::sequenced_lockstep(qos_)),
      lanes_(make_lanes(common, world_params(sim_cfg, svc, environment), svc, sim_cfg.plant.speed_ftps,
                        qos_.at("command").lease_s, sequenced_)),
      lane_index_(index_lanes(lanes_)),
      link_(node::make_participant(common), qos_),
      status_topic_(dds::make_topic<dive_PlantStatus>(link_.participant, qos_)),
      status_writer_(link_.participant, status_topic_, dds::profile_for<dive_PlantStatus>(qos_)),
      heartbeat_(node::make_heartbeat(common)),
      waitset_(link_.participant),
      command_ready_(link_.command_reader),
      watchdog_command_ready_(link_.watchdog_command_reader),
      shutdown_(waitset_),
      lockstep_done_(link_.participant),
      ack_due_guard_(link_.participant),
      gate_(link_.command_reader.handle(), {qos_.at("command").ownership_strength}),
      watchdog_gate_(link_.watchdog_command_reader.handle(),
                     {qos_.at("command_backup").ownership_strength, qos_.at("command_override").ownership_strength}),
      stamp_limits_(node::stamp_limits(wire.max_clock_skew_s)),
      holds_(hold_at_s, 1.0 / svc.rate_hz) {
  using Role = PlantLane::Arbiter::Role;
  if (!lockstep_ && node::sequenced_lockstep(qos_))
    throw config::ConfigError(common.config_dir + "/qos.yaml: profiles.command.ownership: shared (sequenced "
                              "lockstep) needs plant.mode lockstep (allowed: exclusive in realtime)");
  autopilot_roles_[qos_.at("command").ownership_strength] = Role::Autopilot;
  watchdog_roles_[qos_.at("command_backup").ownership_strength] = Role::Standby;
  watchdog_roles_[qos_.at("command_override").ownership_strength] = Role::Override;
  watchdog_strengths_ = {qos_.at("command_backup").ownership_strength, qos_.at("command_override").ownership_strength};
  waitset_.attach(command_ready_);
  waitset_.attach(watchdog_command_ready_);
  if (sequenced_) spdlog::info("dive-plant: sequenced lockstep (shared command ownership): each step's planes by role");
  if (!holds_.empty()) spdlog::info("dive-plant: {} hold points (release: SIGUSR1)", holds_.steps().size());
  const std::string vehicles =
      lanes_.size() == 1 ? "vehicle '" + lanes_.front().vehicle_id() + "'"
                         : std::to_string(lanes_.size()) + " vehicles ('" + lanes_.front().vehicle_id() + "' .. '" +
                               lanes_.back().vehicle_id() + "', disturbance seeds derived per vehicle)";
  spdlog::info("dive-plant: {} domain {} mode {} at {} Hz (dt {} s), disturbance {}x, {} gust steps, "
               "sensor dropout probability {}",
               vehicles, common.domain, svc.mode, svc.rate_hz, 1.0 / svc.rate_hz, sim_cfg.disturbance.scale,
               environment.gusts.size(), environment.sensor.dropout_probability);
}

double PlantNode::monotonic_s() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

void PlantNode::send(PlantLane& lane, const dive_VehicleState& state) {
  if (lane.state_written(link_.state_writer.try_write(state), link_.state_writer.topic_name()))
    heartbeat_.beat();  // only a plant that publishes is healthy
}

// Returns false when the sensor model dropped this sample.
bool PlantNode::publish(PlantLane& lane) {
  const auto* state = lane.measured_state(dds::wall_clock_ns(), Clock::now());
  if (state == nullptr) return false;
  send(lane, *state);
  return true;
}

void PlantNode::publish_status(PlantLane& lane) {
  lane.set_security(link_.participant.secure(), dds::security_refusals());
  const auto& status = lane.status(dds::wall_clock_ns(), overruns_, Clock::now());
  lane.status_written(status_writer_.try_write(status), status_writer_.topic_name());
}

void PlantNode::statuses_due() {
  const auto now = Clock::now();
  for (auto& lane : lanes_)
    if (lane.status_due(now)) publish_status(lane);
}

PlantLane* PlantNode::lane_for(const dive_HydroplaneCommand& c) {
  const std::string_view id(c.vehicle_id, strnlen(c.vehicle_id, sizeof c.vehicle_id));
  const auto it = std::lower_bound(lane_index_.begin(), lane_index_.end(), id,
                                   [](const auto& entry, std::string_view key) { return entry.first < key; });
  if (it == lane_index_.end() || it->first != id) return nullptr;
  return &lanes_[it->second];
}

// One sample: the writer gate first, then to its vehicle's lane (none: another plant's vehicle, ignored),
// the wire checks (fields, stamp, seq moving forward per writer), and applied. A command that changes the source publishes the lane's status at once.
// A writer of a strength no configured role has is refused whichever vehicle it names, and counted in the
// status of its vehicle or, when that is not one of ours, of every vehicle this plant serves: a foreign
// writer on the domain is everyone's concern (and a typo'd vehicle id must not hide it).
void PlantNode::dispatch(const dds::Sample<dive_HydroplaneCommand>& sample, Partition from) {
  if (!sample.info.valid_data) return;
  const auto& c = sample.data;
  PlantLane* lane = lane_for(c);
  auto& gate = from == Partition::Watchdog ? watchdog_gate_ : gate_;
  const auto verdict = gate.judge(sample.info.publication_handle);
  if (!verdict.allowed) {
    const auto writer = static_cast<std::uint64_t>(sample.info.publication_handle);
    const std::uint64_t refused = gate_.refused_writers() + watchdog_gate_.refused_writers();
    const char* partition = from == Partition::Watchdog ? "watchdog" : "autopilot";
    if (lane != nullptr) {
      lane->command_foreign(c, writer, verdict.strength, partition, verdict.first_sample, refused);
    } else {
      for (auto& l : lanes_) l.command_foreign(c, writer, verdict.strength, partition, verdict.first_sample, refused);
    }
    return;
  }
  if (lane == nullptr) return;
  if (!node::finite(c)) return lane->command_nonfinite(c);
  if (const auto why = node::invalid_reason(c); !why.empty()) return lane->command_invalid(c, why);
  const std::int64_t now_ns = dds::wall_clock_ns();
  if (const auto why = node::stamp_reason(c, now_ns, stamp_limits_); !why.empty()) return lane->command_invalid(c, why);
  // Last: only a sample that is otherwise valid becomes its writer's last.
  if (const auto why = command_progress_.check(sample.info.publication_handle, sample.info.instance_handle, c.seq);
      !why.empty())
    return lane->command_invalid(c, why);
  const auto& roles = from == Partition::Watchdog ? watchdog_roles_ : autopilot_roles_;
  const auto role = verdict.strength ? roles.find(*verdict.strength) : roles.end();
  if (role == roles.end()) return;  // the gate allows only these strengths: not reached
  if (sequenced_) {
    if (lane->offer_command(c, role->second, monotonic_s(), now_ns)) publish_status(*lane);
    return;
  }
  if (lane->apply_command(c, role->second, monotonic_s(), now_ns)) publish_status(*lane);
}

// Takes every pending command (in batches of the reader's size; at most one batch per lane and one
// more per call, so a flood cannot starve the tick).
void PlantNode::take_commands() {
  // The watchdog's first: an override taken in the same pass as an autopilot command outranks it.
  take_commands(link_.watchdog_command_reader, Partition::Watchdog);
  take_commands(link_.command_reader, Partition::Autopilot);
}

void PlantNode::take_commands(dds::Reader<dive_HydroplaneCommand>& reader, Partition from) {
  constexpr std::size_t kTakeBatch = dds::Reader<dive_HydroplaneCommand>::kBatch;
  for (std::size_t batches = 0; batches <= lanes_.size(); ++batches) {
    const auto n = reader.try_take_samples(batch_, kTakeBatch);
    if (n < 0) {
      if (++take_errors_ == 1 || take_errors_ % 100 == 0)
        spdlog::error("taking commands failed, {} times so far", take_errors_);
      return;
    }
    for (const auto& sample : batch_) dispatch(sample, from);
    if (static_cast<std::size_t>(n) < kTakeBatch) return;
  }
}

bool PlantNode::lane_done(const PlantLane& lane, std::uint64_t max_steps) {
  return max_steps > 0 && lane.steps() >= max_steps;
}

bool PlantNode::all_done(std::uint64_t max_steps) const {
  if (max_steps == 0) return false;
  return std::all_of(lanes_.begin(), lanes_.end(), [&](const PlantLane& l) { return lane_done(l, max_steps); });
}

// Lockstep: steps the lane once, and on until a state is published (a sample the sensor model dropped
// awaits no answer), unless it reached max_steps.
void PlantNode::advance_lockstep(PlantLane& lane, std::uint64_t max_steps) {
  if (ack_due_) return;  // the main thread waits for the readers first (pace_lockstep)
  do {
    if (lane_done(lane, max_steps)) return;
    lane.step();
  } while (!publish(lane));
  if (++states_since_ack_ >= static_cast<std::uint64_t>(svc_.lockstep_ack_period_steps)) {
    ack_due_ = true;
    ack_due_guard_.set(true);
  }
}

// On the main thread, without lanes_mutex_ (the listener keeps taking commands meanwhile). A reader that
// does not acknowledge in time (stopped, dead and not yet unmatched) is waited for no longer: it may then
// lose states, which its own sequence numbers show.
void PlantNode::pace_lockstep() {
  {
    const std::lock_guard lock(lanes_mutex_);
    if (!ack_due_) return;
    if (ack_periods_to_skip_ > 0) {
      --ack_periods_to_skip_;
      ack_due_ = false;
      states_since_ack_ = 0;
      ack_due_guard_.set(false);
      return;
    }
  }
  bool acked = false;
  try {
    acked = link_.state_writer.wait_for_acks(std::chrono::duration_cast<dds::Duration>(
        std::chrono::duration<double>(svc_.lockstep_ack_timeout_s)));
  } catch (const std::exception& e) {  // counted as a timeout: the loop goes on
    spdlog::error("dive-plant: waiting for the state readers' acknowledgements: {}", e.what());
  }
  const std::lock_guard lock(lanes_mutex_);
  ++ack_waits_;
  if (!acked && ack_timeouts_++ % 100 == 0)
    spdlog::warn("dive-plant: a state reader did not acknowledge within {} s ({} of {} waits): it may lose states",
                 svc_.lockstep_ack_timeout_s, ack_timeouts_, ack_waits_);
  ack_timeouts_in_a_row_ = acked ? 0 : ack_timeouts_in_a_row_ + 1;
  if (ack_timeouts_in_a_row_ >= kAckTimeoutsBeforeSkipping && link_.command_reader.liveliness_changed().not_alive_count > 0) {
    ack_timeouts_in_a_row_ = 0;
    ack_periods_to_skip_ = kAckPeriodsSkipped;
  }
  ack_due_ = false;
  states_since_ack_ = 0;
  ack_due_guard_.set(false);
}

void PlantNode::run_realtime(std::uint64_t max_steps) {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / svc_.rate_hz / svc_.time_multiplier));
  auto next = Clock::now() + period;
  for (auto& lane : lanes_) publish(lane);
  auto tick_ended = Clock::now();
  Clock::duration last_tick = Clock::duration::zero();
  while (!shutdown_.requested() && !all_done(max_steps)) {
    std::this_thread::sleep_until(next);  // absolute deadline: no drift
    const auto woke = Clock::now();
    next += period;
    if (woke > next) {  // overran a whole period: count it, do not try to catch up
      ++overruns_;
      log_overrun(woke, woke - (next - period), last_tick, woke - tick_ended);
      next = woke + period;
    }
    take_commands();
    const double now_s = monotonic_s();
    for (auto& lane : lanes_) {
      if (lane_done(lane, max_steps)) continue;
      lane.apply_timeout(now_s);
      lane.step();
      publish(lane);
    }
    statuses_due();
    tick_ended = Clock::now();
    last_tick = tick_ended - woke;
  }
}

// Says when and by how much, and whether the tick itself ran long (a blocked write) or the thread woke
// late (the scheduler): the counter alone cannot tell a join-time stall from a starved core.
// The time is CLOCK_MONOTONIC (steady_clock), as cyclictest's spike stamps, to line the two up.
void PlantNode::log_overrun(Clock::time_point woke, Clock::duration late, Clock::duration last_tick,
                            Clock::duration slept) const {
  const auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  if (overruns_ <= kOverrunsLogged || overruns_ % 100 == 0)
    spdlog::warn("dive-plant: overrun {} at {:.3f} s (monotonic {:.6f} s): woke {:.1f} ms after its deadline "
                 "(period {:.1f} ms); the tick before took {:.1f} ms, then slept {:.1f} ms",
                 overruns_, monotonic_s(), std::chrono::duration<double>(woke.time_since_epoch()).count(), ms(late),
                 1e3 / svc_.rate_hz / svc_.time_multiplier, ms(last_tick), ms(slept));
}

PlantNode::~PlantNode() { set_command_listener(false); }

void PlantNode::on_command_available(dds_entity_t /*reader*/, void* self) {
  auto* node = static_cast<PlantNode*>(self);
  try {
    const std::lock_guard lock(node->lanes_mutex_);
    node->advance_answered_locked();
    node->statuses_due();  // as often as the loop before the listener checked them: each command
    if (node->all_done(node->max_steps_)) node->lockstep_done_.set(true);
  } catch (const std::exception& e) {  // never into Cyclone's thread; the main thread's pass retries
    spdlog::error("dive-plant: command listener: {}", e.what());
  }
}

// Adds (or removes) data_available to the command reader's listener, keeping the writer gate's
// subscription_matched callback (node::CommandWriterGate) with its own argument.
void PlantNode::set_command_listener(bool on) {
  if (on == listener_set_) return;
  dds_listener_t* listener = dds_create_listener(nullptr);
  if (listener == nullptr) {
    if (on) throw std::runtime_error("dds_create_listener failed");
    return;
  }
  for (const dds_entity_t reader : {link_.command_reader.handle(), link_.watchdog_command_reader.handle()}) {
    dds_return_t rc = dds_get_listener(reader, listener);
    if (rc == DDS_RETCODE_OK)
      rc = dds_lset_data_available_arg(listener, on ? &PlantNode::on_command_available : nullptr, this, true);
    // Removing waits for a callback in progress; none runs after it.
    if (rc == DDS_RETCODE_OK) rc = dds_set_listener(reader, listener);
    if (on && rc != DDS_RETCODE_OK) {
      dds_delete_listener(listener);
      dds::check(rc, "dds_set_listener", link_.command_reader.topic_name());
    }
    if (!on && rc != DDS_RETCODE_OK) spdlog::warn("dive-plant: removing the command listener: {}", dds_strretcode(rc));
  }
  dds_delete_listener(listener);
  listener_set_ = on;
}

void PlantNode::advance_answered_locked() {
  if (all_done(max_steps_)) return;  // the last state's answer is not taken, as before the listener
  take_commands();
  for (auto& lane : lanes_) {
    if (lane_done(lane, max_steps_)) continue;
    if (lane.lockstep_answered() && !held(lane)) advance_lockstep(lane, max_steps_);
  }
}

// Lockstep: each lane advances as soon as the command answering its published step arrived (on the
// listener, or here for what it could not see); a lane still waiting republishes its state every
// lockstep_resend_s (late joiners), and a held lane is released here (SIGUSR1 is counted, not signalled).
void PlantNode::run_lockstep(std::uint64_t max_steps) {
  const auto resend = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(svc_.lockstep_resend_s));
  {
    const std::lock_guard lock(lanes_mutex_);
    max_steps_ = max_steps;
    for (auto& lane : lanes_)
      if (!publish(lane)) advance_lockstep(lane, max_steps);
  }
  waitset_.detach(command_ready_);
  waitset_.detach(watchdog_command_ready_);
  waitset_.attach(lockstep_done_);
  waitset_.attach(ack_due_guard_);
  set_command_listener(true);
  while (!shutdown_.requested()) {
    pace_lockstep();
    Clock::time_point wake;
    {
      const std::lock_guard lock(lanes_mutex_);
      advance_answered_locked();
      const auto now = Clock::now();
      wake = now + resend;
      for (auto& lane : lanes_) {
        if (lane_done(lane, max_steps)) continue;
        // Still answered after the pass above: held at a hold point, republishing as while unanswered.
        if (now - lane.last_sent() >= resend) {
          if (sequenced_) poll_watchdog(lane);
          send(lane, lane.resent_state(dds::wall_clock_ns(), now));
        }
        wake = std::min(wake, lane.last_sent() + resend);
      }
      statuses_due();
      if (all_done(max_steps)) break;
    }
    waitset_.wait(std::chrono::duration_cast<dds::Duration>(std::max(wake - Clock::now(), Clock::duration::zero())));
  }
  set_command_listener(false);
}

// Sequenced lockstep: whether a watchdog is matched, asked while a step waits or is held (a watchdog
// killed at a hold point is unmatched when its participant's lease ends; the runner waits for that).
void PlantNode::poll_watchdog(PlantLane& lane) {
  const auto writers = static_cast<std::uint32_t>(watchdog_gate_.matched_with(watchdog_strengths_));
  if (lane.set_watchdog_writers(writers, monotonic_s(), dds::wall_clock_ns())) publish_status(lane);
}

bool PlantNode::held(PlantLane& lane) {
  if (!holds_.holds_at(lane.steps())) return false;
  if (!holding_) {
    holding_ = true;
    lane.set_holding(true);
    publish_status(lane);
    spdlog::info("hold at step {} ({:.3f} s): waiting for SIGUSR1", lane.steps(), static_cast<double>(lane.steps()) / svc_.rate_hz);
  }
  if (release_.count() <= releases_seen_) return true;
  ++releases_seen_;
  holds_.release(lane.steps());
  holding_ = false;
  lane.set_holding(false);
  publish_status(lane);
  spdlog::info("released at step {}, {} hold points left", lane.steps(), holds_.remaining());
  return false;
}

void PlantNode::wait_for_recorder(double timeout_s) {
  (void)node::wait_for_recorder("dive-plant", link_.participant, {&link_.state_writer, &status_writer_}, timeout_s,
                                [this] { return shutdown_.requested(); });
}

void PlantNode::run(std::uint64_t max_steps) {
  if (lockstep_) run_lockstep(max_steps);
  else run_realtime(max_steps);
  // The final counters, for a recorder still running (the soak stops it last).
  for (auto& lane : lanes_) publish_status(lane);
  status_writer_.wait_for_acks(std::chrono::milliseconds(500));
  for (const auto& lane : lanes_) lane.log_summary(overruns_, gate_.refused_writers() + watchdog_gate_.refused_writers());
  if (lockstep_)
    spdlog::info("dive-plant: lockstep back-pressure: {} waits for the state readers, {} timed out", ack_waits_,
                 ack_timeouts_);
}

}  // namespace dive::plant
