#include "autopilot_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>

#include "dds/error.hpp"
#include "dds/strings.hpp"
#include "model/units.hpp"
#include "node/recorder_wait.hpp"
#include "node/wire.hpp"

namespace dive::autopilot {

using model::kRadPerDeg;

namespace {
SampleOrigin origin_of(const dds_sample_info_t& info) { return {info.publication_handle, info.instance_handle}; }

// How long the main loop waits when no heartbeat is configured: only the shutdown guard needs it then.
constexpr auto kIdleWait = std::chrono::milliseconds(500);
}  // namespace

AutopilotNode::AutopilotNode(const node::CommonOptions& common, const std::string& source_id,
                             const sim::SimConfig& sim_cfg, const node::AutopilotServiceParams& svc,
                             node::StampLimits stamp_limits)
    : common_(common),
      dds_(common),
      mode_reader_(dds_.reader(dds_.event)),
      state_reader_(node::sequenced_lockstep(dds_.qos) ? dds_.deep_reader(dds_.state) : dds_.reader(dds_.state)),
      reference_reader_(dds_.participant, dds_.reference,
                        node::hearing_every_vehicle(dds::profile_for<dive_DepthReference>(dds_.qos))),
      reference_writers_(reference_reader_.handle()),
      command_writer_(dds_.writer(dds_.command)),
      status_writer_(dds_.writer(dds_.status)),
      waitset_(dds_.participant),
      mode_ready_(mode_reader_),
      reference_ready_(reference_reader_),
      shutdown_(waitset_),
      heartbeat_(node::make_heartbeat(common)) {
  const bool fleet = common.vehicle_ids.size() > 1;
  const node::WireLimits wire_limits{sim_cfg.plant.plane_limit_deg * kRadPerDeg};
  lanes_.reserve(common.vehicle_ids.size());
  for (const auto& id : common.vehicle_ids) {
    lane_index_.emplace(id, lanes_.size());
    lanes_.emplace_back(id, source_id, make_depth_autopilot(sim_cfg, svc), svc, wire_limits, stamp_limits,
                        fleet);
    lanes_.back().set_secured(dds_.participant.secure());
  }
  waitset_.attach(reference_ready_);
  waitset_.attach(mode_ready_);
  if (fleet)
    spdlog::info("dive-autopilot: {} vehicles ({} .. {}) domain {}, au {}, Gamma {}, sub-step {} s", lanes_.size(),
                 common.vehicle_ids.front(), common.vehicle_ids.back(), common.domain,
                 sim_cfg.scenario.uncertainty_au, sim_cfg.autopilot.gamma, sim_cfg.autopilot.max_substep_s);
  else
    spdlog::info("dive-autopilot: vehicle '{}' domain {}, au {}, Gamma {}, sub-step {} s", common.vehicle_ids.front(),
                 common.domain, sim_cfg.scenario.uncertainty_au, sim_cfg.autopilot.gamma, sim_cfg.autopilot.max_substep_s);
}

AutopilotNode::~AutopilotNode() {
  // Waits for a callback in progress, then no more run: the members go after this.
  (void)dds_set_listener(state_reader_.handle(), nullptr);
}

void AutopilotNode::on_state_available(dds_entity_t /*reader*/, void* self) {
  auto* node = static_cast<AutopilotNode*>(self);
  const std::lock_guard lock(node->lanes_mutex_);
  node->service_inputs_locked();
}

void AutopilotNode::wait_for_recorder(double timeout_s) {
  (void)node::wait_for_recorder("dive-autopilot", dds_.participant, {&command_writer_, &status_writer_}, timeout_s,
                                [this] { return shutdown_.requested(); });
}

// From here on states are answered on Cyclone's thread, and run() exists: every member the listener
// touches exists. Not in the constructor, so that wait_for_recorder() comes before the first answer.
void AutopilotNode::answer_states_on_arrival() {
  dds_listener_t* listener = dds_create_listener(this);
  if (listener == nullptr) throw std::runtime_error("dds_create_listener failed");
  dds_lset_data_available(listener, &AutopilotNode::on_state_available);
  const dds_return_t rc = dds_set_listener(state_reader_.handle(), listener);
  dds_delete_listener(listener);  // dds_set_listener copied it
  dds::check(rc, "dds_set_listener", state_reader_.topic_name());
}

void AutopilotNode::run() {
  answer_states_on_arrival();
  {
    // The states that came before the listener (a data_available already raised may not call it again).
    const std::lock_guard lock(lanes_mutex_);
    service_inputs_locked();
  }
  const auto wait = heartbeat_.enabled() ? std::chrono::milliseconds(common_.heartbeat_interval_ms) : kIdleWait;
  while (!shutdown_.requested()) {
    waitset_.wait(wait);
    {
      const std::lock_guard lock(lanes_mutex_);
      service_inputs_locked();  // references and events; states only if the listener left one
    }
    if (answered_.exchange(false)) heartbeat_.beat();
  }
  const std::lock_guard lock(lanes_mutex_);
  std::uint32_t rejected = 0;
  for (const auto& lane : lanes_) rejected += lane.rejected();
  spdlog::info("dive-autopilot: stopped ({} references rejected, {} write failures, {} take errors)", rejected,
               write_failures_, take_errors_);
}

void AutopilotNode::service_inputs_locked() {
  take_references_locked();
  take_mode_locked();
  take_states_locked();
}

// The lane of a sample's vehicle_id (an idlc char array of `capacity` bytes, maybe not NUL-terminated
// if a peer misbehaves), or nullptr for a vehicle this process does not serve.
AutopilotLane* AutopilotNode::lane_for(const char* vehicle_id, std::size_t capacity) {
  const std::size_t n = strnlen(vehicle_id, capacity);
  if (n == capacity) {  // unterminated: whose it is cannot be told
    if (++unreadable_vehicle_ids_ == 1 || unreadable_vehicle_ids_ % 100 == 0)
      spdlog::warn("sample with a vehicle_id that is not NUL-terminated dropped ({} so far)", unreadable_vehicle_ids_);
    return nullptr;
  }
  const auto it = lane_index_.find(std::string_view(vehicle_id, n));
  return it == lane_index_.end() ? nullptr : &lanes_[it->second];
}

void AutopilotNode::count_take_error(dds_return_t rc, const char* topic) {
  if (++take_errors_ == 1 || take_errors_ % 100 == 0)
    spdlog::warn("dds_take({}): {} ({} take errors so far)", topic, dds_strretcode(rc), take_errors_);
}

void AutopilotNode::count_write_failure(const dds::WriteStatus& w, const char* topic, const AutopilotLane& lane) {
  if (++write_failures_ == 1 || write_failures_ % 100 == 0)
    spdlog::warn("{}{} ({} write failures so far)", lane.log_prefix(), w.message(topic), write_failures_);
}

void AutopilotNode::take_references_locked() {
  const auto now_ns = dds::wall_clock_ns();
  const auto rc = references_.take_each(reference_reader_.handle(), [&](const dive_DepthReference& r,
                                                                        const dds_sample_info_t& info) {
    auto* lane = lane_for(r.vehicle_id, sizeof r.vehicle_id);
    if (lane == nullptr) return;
    if (const auto why = reference_writers_.refusal(info.publication_handle, lane->vehicle_id()); !why.empty())
      lane->refuse_reference(r, why);
    else
      lane->on_reference(r, now_ns, origin_of(info));
  });
  if (rc < 0) count_take_error(rc, "dive/depth_reference");
}

void AutopilotNode::take_mode_locked() {
  const auto now_ns = dds::wall_clock_ns();
  const auto rc = events_.take_each(mode_reader_.handle(), [&](const dive_SupervisorEvent& e,
                                                               const dds_sample_info_t& info) {
    if (auto* lane = lane_for(e.vehicle_id, sizeof e.vehicle_id)) lane->on_mode(e, now_ns, origin_of(info));
  });
  if (rc < 0) count_take_error(rc, "dive/supervisor_event");
}

void AutopilotNode::take_states_locked() {
  const auto rc = states_.take_each(state_reader_.handle(), [&](const dive_VehicleState& s,
                                                                const dds_sample_info_t& info) {
    auto* lane = lane_for(s.vehicle_id, sizeof s.vehicle_id);
    if (lane == nullptr || !lane->on_state(s, dds::wall_clock_ns(), origin_of(info))) return;
    if (const auto w = command_writer_.try_write(lane->command()); w) {
      lane->command_written();
      answered_.store(true, std::memory_order_relaxed);
    } else {
      count_write_failure(w, "dive/hydroplane_command", *lane);
    }
    if (const auto w = status_writer_.try_write(lane->status()); w)
      lane->status_written();
    else
      count_write_failure(w, "dive/autopilot_status", *lane);
  });
  if (rc < 0) count_take_error(rc, "dive/vehicle_state");
}

}  // namespace dive::autopilot
