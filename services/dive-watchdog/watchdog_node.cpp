#include "watchdog_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cstring>

#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/recorder_wait.hpp"
#include "node/wire.hpp"

namespace dive::watchdog {
namespace {
namespace sv = supervision;
// Ages are judged on awake time (control/awake_clock.hpp): a gap between two loop readings longer than
// two wait slices is the watchdog's own stall, counted as two slices.
constexpr double kAwakeMaxStepS = 2.0 * std::chrono::duration<double>(WatchdogLane::kWaitSlice).count();

// Takes everything `reader` holds into `out` (valid and invalid samples), batch by batch; a failed take
// is counted in `errors` and ends this cycle's taking (the rest waits for the next cycle).
template <typename T>
void take_all(const dds::Reader<T>& reader, std::vector<dds::Sample<T>>& out, std::vector<dds::Sample<T>>& batch,
              std::uint64_t& errors) {
  out.clear();
  while (true) {
    const dds_return_t n = reader.try_take_samples(batch, dds::Reader<T>::kBatch);
    if (n < 0) {
      ++errors;
      return;
    }
    out.insert(out.end(), batch.begin(), batch.end());
    if (static_cast<std::size_t>(n) < dds::Reader<T>::kBatch) return;
  }
}

std::string_view key_view(const char* chars, std::size_t n) { return {chars, strnlen(chars, n)}; }
}  // namespace

// "" when the sample's stamp is not ahead of this host's clock beyond the skew bound and its seq (and
// `step`, where the writer counts it) moves forward for its writer and vehicle; else why not.
template <typename T>
std::string WatchdogNode::moves_forward(const dds::Sample<T>& sample, node::WriterProgress& progress,
                                        std::optional<std::uint64_t> step) const {
  if (auto why = node::stamp_reason(sample.data, dds::wall_clock_ns(), stamp_limits_); !why.empty()) return why;
  return progress.check(sample.info.publication_handle, sample.info.instance_handle, sample.data.seq, step);
}

WatchdogNode::WatchdogNode(const node::CommonOptions& common, const sim::SimConfig& sim_cfg,
                           const node::ServiceConfig& svc, const config::WatchdogConfig& wd)
    : dds_(common),
      request_topic_(dds::make_topic<dive_OperatorRequest>(dds_.participant, dds_.qos)),
      state_reader_(dds_.reader(dds_.state)),
      status_reader_(dds_.reader(dds_.status)),
      request_reader_(dds_.participant, request_topic_,
                      node::hearing_every_vehicle(dds::profile_for<dive_OperatorRequest>(dds_.qos))),
      request_writers_(request_reader_.handle()),
      standby_writer_(dds_.writer(dds_.command, "command_backup")),
      override_writer_(dds_.writer(dds_.command, "command_override")),
      reference_writer_(dds_.writer(dds_.reference)),
      event_writer_(dds_.writer(dds_.event)),
      waitset_(dds_.participant),
      state_ready_(state_reader_),
      status_ready_(status_reader_),
      request_ready_(request_reader_),
      shutdown_(waitset_),
      writers_{standby_writer_, override_writer_, reference_writer_, event_writer_},
      sequenced_(node::sequenced_lockstep(dds_.qos)),
      nominal_model_(sim_cfg.plant),
      stamp_limits_(node::stamp_limits(svc.wire.max_clock_skew_s)),
      state_limits_{sim_cfg.plant.plane_limit_deg * model::kRadPerDeg},
      awake_(kAwakeMaxStepS),
      heartbeat_(node::make_heartbeat(common)) {
  for (const dds::Entity* e : {static_cast<const dds::Entity*>(&state_ready_),
                               static_cast<const dds::Entity*>(&status_ready_),
                               static_cast<const dds::Entity*>(&request_ready_)})
    waitset_.attach(*e);
  const bool fleet = common.vehicle_ids.size() > 1;
  lanes_.reserve(common.vehicle_ids.size());  // lanes hold references: never reallocated after this
  for (const auto& id : common.vehicle_ids) {
    lane_index_.emplace(id, lanes_.size());
    lanes_.emplace_back(id, fleet ? "[" + id + "] " : std::string{}, sim_cfg, nominal_model_, svc, wd, writers_,
                        invalid_, sequenced_);
    lanes_.back().set_secured(dds_.participant.secure());
  }
  if (sequenced_)
    spdlog::info("dive-watchdog: sequenced lockstep (shared command ownership): one verdict per state, paired "
                 "with the autopilot's status of the same step");
  lane_touched_.assign(lanes_.size(), false);
  if (fleet)
    spdlog::info("dive-watchdog: {} vehicles ({} .. {}) domain {}, recovery {} s, status deadline {} s", lanes_.size(),
                 common.vehicle_ids.front(), common.vehicle_ids.back(), common.domain, wd.supervisor.recovery_s,
                 wd.supervisor.status_deadline_s);
  else
    spdlog::info("dive-watchdog: vehicle '{}' domain {}, recovery {} s, status deadline {} s", common.vehicle_id,
                 common.domain, wd.supervisor.recovery_s, wd.supervisor.status_deadline_s);
}

double WatchdogNode::awake_now_s() {
  return awake_.advance(std::chrono::duration<double>(Clock::now() - started_at_).count());
}

WatchdogLane* WatchdogNode::lane_for(std::string_view vehicle_id) {
  const auto it = lane_index_.find(vehicle_id);
  if (it == lane_index_.end()) return nullptr;
  lane_touched_[it->second] = true;
  return &lanes_[it->second];
}

template <std::size_t N>
WatchdogLane* WatchdogNode::lane_for(const char (&vehicle_id)[N]) {
  return lane_for(key_view(vehicle_id, N));
}

void WatchdogNode::wait_for_recorder(double timeout_s) {
  (void)node::wait_for_recorder("dive-watchdog", dds_.participant,
                                {&standby_writer_, &override_writer_, &reference_writer_, &event_writer_}, timeout_s,
                                [this] { return shutdown_.requested(); });
}

void WatchdogNode::run() {
  for (auto& lane : lanes_) lane.start();
  while (!shutdown_.requested()) {
    const bool timed_out = waitset_.wait(WatchdogLane::kWaitSlice).timed_out();
    std::fill(lane_touched_.begin(), lane_touched_.end(), false);
    take_operator_requests();
    take_statuses();
    take_all(state_reader_, states_, state_batch_, take_errors_);
    for (const auto& s : states_)
      if (s.info.valid_data && node::valid_string(s.data.vehicle_id)) (void)lane_for(s.data.vehicle_id);
    // Due: a sample of its vehicle arrived, nothing arrived at all, or one wait slice since its last cycle.
    const auto now = Clock::now();
    for (std::size_t i = 0; i < lanes_.size(); ++i)
      if (!lane_touched_[i] && (timed_out || now - lanes_[i].last_cycle() >= WatchdogLane::kWaitSlice))
        lane_touched_[i] = true;
    for (std::size_t i = 0; i < lanes_.size(); ++i)
      if (lane_touched_[i]) lanes_[i].begin_cycle();
    take_states();
    poll_status_liveliness();
    const double awake_s = awake_now_s();
    for (std::size_t i = 0; i < lanes_.size(); ++i) {
      auto& lane = lanes_[i];
      const bool alive = status_writer_alive(lane.status_writer());
      if (!sequenced_) {
        if (lane_touched_[i]) lane.end_cycle(awake_s, awake_.since_last_stall_s(), alive);
        continue;
      }
      // Sequenced lockstep: a verdict per state, once its status is in (WatchdogLane::process_ready);
      // without states, only a silent plant is judged.
      if (lane.process_ready(awake_s, awake_.since_last_stall_s(), alive) > 0)
        heartbeat_.beat();
      else if (lane_touched_[i] && lane.plant_silent(awake_s))
        lane.end_cycle(awake_s, awake_.since_last_stall_s(), alive);
    }
  }
  std::uint64_t override_failures = 0;
  std::array<std::size_t, 3> in_mode{};  // lanes per Mode, for the fleet's summary
  for (const auto& lane : lanes_) {
    override_failures += lane.override_write_failures();
    ++in_mode[static_cast<std::size_t>(lane.mode())];
    if (lanes_.size() > 1) spdlog::info("[{}] stopped in mode {}", lane.vehicle_id(), sv::to_string(lane.mode()));
  }
  const std::string modes = lanes_.size() == 1
      ? sv::to_string(lanes_.front().mode())
      : fmt::format("NOMINAL {} / BACKUP {} / SAFE {} of {} vehicles", in_mode[0], in_mode[1], in_mode[2], lanes_.size());
  spdlog::info("dive-watchdog: stopped in mode {} ({} override write failures, {} take errors, {:.2f} s not "
               "scheduled)", modes, override_failures, take_errors_, awake_.stalled_s());
}

void WatchdogNode::take_operator_requests() {
  take_all(request_reader_, requests_, request_batch_, take_errors_);
  for (const auto& r : requests_) {
    if (!r.info.valid_data) continue;
    if (const auto why = node::invalid_reason(r.data); !why.empty()) {
      invalid_.count("operator request", why);
      continue;
    }
    if (const auto why = moves_forward(r, request_progress_, std::nullopt); !why.empty()) {
      invalid_.count("operator request", why);
      continue;
    }
    if (r.data.kind != dive_OPERATOR_RESUME) continue;
    auto* lane = lane_for(r.data.vehicle_id);
    if (lane == nullptr) continue;
    if (const auto why = request_writers_.refusal(r.info.publication_handle, lane->vehicle_id()); !why.empty()) {
      invalid_.count("operator request", why);
      continue;
    }
    lane->request_resume();
  }
}

// Invalid samples (valid_data false) carry only the key: they report that this vehicle's status
// instance lost its writers (lease ended, writer deleted) or was disposed.
void WatchdogNode::take_statuses() {
  take_all(status_reader_, statuses_, status_batch_, take_errors_);
  for (const auto& s : statuses_) {
    if (!node::valid_string(s.data.vehicle_id)) {
      if (s.info.valid_data) invalid_.count("autopilot status", node::invalid_reason(s.data));
      continue;
    }
    auto* lane = lane_for(s.data.vehicle_id);
    if (lane == nullptr) continue;  // another watchdog's vehicle
    bool valid = s.info.valid_data;
    if (valid)
      if (const auto why = node::invalid_reason(s.data); !why.empty()) {
        invalid_.count("autopilot status", why);
        valid = false;
      }
    // Its step echoes the plant's (back after a plant restart): seq only. A restarted autopilot is a new
    // writer, so its status sequence starting again reaches the lane (WatchdogLane::on_status).
    if (valid)
      if (const auto why = moves_forward(s, status_progress_, std::nullopt); !why.empty()) {
        invalid_.count("autopilot status", why);
        valid = false;
      }
    if (s.info.valid_data) mark_status_writer(s.info.publication_handle, true);  // its sample: it lives
    lane->on_status(s.data, valid, s.info.instance_state == dds::InstanceState::Alive, s.info.publication_handle,
                    awake_now_s());
  }
}

// Cyclone 0.10 reports a writer's lease ending only in the reader's liveliness status, not in the
// instances it wrote (measured: after a SIGKILL the status reader went alive_count 1 -> 0 in 0.7 s,
// and no status sample, valid or not, ever reported NOT_ALIVE, neither then nor when the writer was
// deleted). The status names the writer of its latest change: polled every cycle, that writer is marked
// dead or alive. Two changes between polls are seen as the last one only; the status deadline (shorter
// than the lease) still judges every vehicle on its own.
void WatchdogNode::poll_status_liveliness() {
  const auto lc = status_reader_.liveliness_changed();
  any_status_writer_alive_ = lc.alive_count > 0;
  if (lc.alive_count_change < 0 || (lc.alive_count_change == 0 && lc.not_alive_count_change != 0))
    mark_status_writer(lc.last_publication_handle, false);
  else if (lc.alive_count_change > 0)
    mark_status_writer(lc.last_publication_handle, true);
}

void WatchdogNode::mark_status_writer(std::uint64_t publication_handle, bool alive) {
  const auto it = std::find(dead_status_writers_.begin(), dead_status_writers_.end(), publication_handle);
  if (alive && it != dead_status_writers_.end()) dead_status_writers_.erase(it);
  if (!alive && it == dead_status_writers_.end()) dead_status_writers_.push_back(publication_handle);
}

bool WatchdogNode::status_writer_alive(std::uint64_t publication_handle) const {
  return any_status_writer_alive_ && std::find(dead_status_writers_.begin(), dead_status_writers_.end(),
                                               publication_handle) == dead_status_writers_.end();
}

void WatchdogNode::take_states() {
  for (const auto& s : states_) {
    if (!s.info.valid_data || !node::valid_string(s.data.vehicle_id)) continue;
    auto* lane = lane_for(s.data.vehicle_id);
    if (lane == nullptr) continue;
    // A malformed state goes on to the lane, which counts it (a non-finite one is a fault it detects);
    // a sound one must also be stamped in time and move forward (a restarted plant is a new writer).
    if (node::finite(s.data) && node::invalid_reason(s.data, state_limits_).empty())
      if (const auto why = moves_forward(s, state_progress_, s.data.step); !why.empty()) {
        invalid_.count("vehicle state", why);
        continue;
      }
    if (sequenced_) lane->queue_state(s.data);
    else if (lane->on_state(s.data, awake_now_s())) heartbeat_.beat();
  }
}

}  // namespace dive::watchdog
