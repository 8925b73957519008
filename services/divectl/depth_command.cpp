// divectl depth: request a depth, wait for the autopilot's acknowledgement, optionally until settled.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "node/vehicle_grant.hpp"
#include "config/config_loader.hpp"
#include "dds/qos_config.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "model/units.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "node/writer_progress.hpp"
#include "session.hpp"
#include "sim/metrics.hpp"

namespace dive::divectl {

// States kept while waiting for the acknowledgement: 65 536 (22 min at 50 Hz, ~13 MB), as deep as the
// divectl_state reader (qos.yaml), so this queue never loses what the reader kept.
constexpr std::size_t kStatesKeptBeforeAck = 65536;

using Clock = std::chrono::steady_clock;
using model::kDegPerRad;

int depth_command(const node::CommonOptions& o, const DepthArgs& a) {
  const auto cfg = node::load_service_config(o.config_dir);
  const double target_m = a.unit == "ft" ? a.value * node::kMPerFt : a.value;
  if (!std::isfinite(target_m) || target_m < cfg.autopilot.min_depth_m || target_m > cfg.autopilot.max_depth_m) {
    std::cerr << "divectl: depth " << a.value << " " << a.unit << " is outside the operating range ["
              << cfg.autopilot.min_depth_m << ", " << cfg.autopilot.max_depth_m << "] m\n";
    return kUsage;
  }
  Session s(o);
  // Both readers exist, and have each taken a first sample of this vehicle, before the request is written:
  // a reader created just before the request is matched to the plant's and the autopilot's writers some
  // steps later (measured by hand: states 252..256 of a realtime 50 Hz plant missed, the autopilot having
  // answered at step 252), and a reader with no sample yet cannot tell a lost acknowledging status from the
  // first one. From the first sample on, reliable delivery and the writers' sequence numbers say what is
  // lost, and a loss is an error (kIncomplete), never a bound.
  auto status_topic = dds::make_topic<dive_AutopilotStatus>(s.participant, s.qos);
  std::optional<dds::Reader<dive_AutopilotStatus>> status_reader;
  status_reader.emplace(s.participant, status_topic, dds::find_profile(s.qos, "divectl_status"));
  const dds::Reader<dive_VehicleState> state_reader(s.participant, s.state_topic,
                                                    dds::find_profile(s.qos, "divectl_state"));
  auto ref_topic = dds::make_topic<dive_DepthReference>(s.participant, s.qos);
  // In the vehicle's partition: an operator's grant may be limited to some vehicles (node/vehicle_grant.hpp).
  dds::Writer<dive_DepthReference> writer(s.participant, ref_topic,
                                          node::addressed_to(dds::profile_for<dive_DepthReference>(s.qos), o.vehicle_id));
  const auto discovery = std::chrono::duration_cast<dds::Duration>(
      std::chrono::duration<double>(cfg.cli.discovery_timeout_s));
  if (!writer.wait_for_readers(1, discovery)) {
    std::cerr << "divectl: no autopilot discovered on domain " << o.domain << " within "
              << cfg.cli.discovery_timeout_s << " s\n";
    return kNoAutopilot;
  }
  // Every state is checked as the services check it (docs/wire-validation.md): fields, stamp, and seq and
  // step moving forward per writer. A refused state is a hole in the record like a lost one: the
  // measurement ends with kIncomplete and says why.
  const node::WireLimits wire_limits{config::load_sim_config(o.config_dir).plant.plane_limit_deg / kDegPerRad};
  const auto stamp_limits = node::stamp_limits(cfg.wire.max_clock_skew_s);
  node::WriterProgress state_progress;
  std::uint64_t states_refused = 0;
  std::string first_refusal;  // "step N: why" of the first refused state
  const auto accepted = [&](const dds::Sample<dive_VehicleState>& sample) {
    std::string why = node::invalid_reason(sample.data, wire_limits);
    if (why.empty()) why = node::stamp_reason(sample.data, dds::wall_clock_ns(), stamp_limits);
    if (why.empty())
      why = state_progress.check(sample.info.publication_handle, sample.info.instance_handle, sample.data.seq,
                                 sample.data.step);
    if (why.empty()) return true;
    if (states_refused++ == 0) first_refusal = "step " + std::to_string(sample.data.step) + ": " + why;
    return false;
  };
  std::deque<dive_VehicleState> since_request;  // this vehicle's states from the first one read, oldest first
  const auto keep_states = [&] {
    for (auto batch = state_reader.take_samples(256); !batch.empty(); batch = state_reader.take_samples(256))
      for (const auto& sample : batch) {
        const auto& st = sample.data;
        if (!sample.info.valid_data || node::sanitized(st.vehicle_id) != o.vehicle_id || !accepted(sample)) continue;
        since_request.push_back(st);
        // Bounded as the reader: a state dropped here before the acknowledgement is read shows as a late
        // start below (the first state kept is after the acknowledged step), so it is counted, not hidden.
        if (since_request.size() > kStatesKeptBeforeAck) since_request.pop_front();
      }
  };
  std::optional<std::uint64_t> last_status_seq;  // of this vehicle's autopilot status, the last one read
  const auto first_deadline = Clock::now() + discovery;
  while ((!last_status_seq || (a.wait && since_request.empty())) && Clock::now() < first_deadline) {
    status_reader->wait_for_data(std::chrono::milliseconds(100));
    if (a.wait) keep_states();
    for (const auto& st : status_reader->take(256))
      if (node::sanitized(st.vehicle_id) == o.vehicle_id) last_status_seq = st.seq;
  }
  if (!last_status_seq) {
    std::cerr << "divectl: the autopilot did not acknowledge vehicle '" << o.vehicle_id << "': no status of it on domain "
              << o.domain << " within " << cfg.cli.discovery_timeout_s << " s (the request was not sent)\n";
    return kNoAutopilot;
  }
  if (a.wait && since_request.empty()) {
    std::cerr << "divectl: no state of vehicle '" << o.vehicle_id << "' from the plant on domain " << o.domain
              << " within " << cfg.cli.discovery_timeout_s << " s (the request was not sent)\n";
    return kNoAutopilot;
  }
  dive_DepthReference ref{};
  dds::set_string(ref.vehicle_id, o.vehicle_id);
  ref.stamp_ns = dds::wall_clock_ns();
  ref.request_id = static_cast<std::uint64_t>(ref.stamp_ns);
  ref.seq = 1;
  ref.target_depth_m = target_m;
  writer.write(ref);
  // Other readers (watchdog, recorder) may match first: only the autopilot's status echoing this
  // request id proves it was received, so the writer (and its transient-local copy) stays until then.
  // The first status echoing it carries the step the manoeuvre starts at; statuses lost before it (a gap
  // in the sequence since the last one read) may have held an earlier acknowledgement.
  std::optional<std::uint64_t> ack_step;
  std::uint64_t ack_statuses_missed = 0;
  const auto ack_deadline = Clock::now() + discovery;
  while (!ack_step && Clock::now() < ack_deadline) {
    status_reader->wait_for_data(std::chrono::milliseconds(100));
    if (a.wait) keep_states();
    for (const auto& st : status_reader->take(256)) {
      if (node::sanitized(st.vehicle_id) != o.vehicle_id || ack_step) continue;
      // A restarted autopilot numbers from 1 again: no gap to measure against the old writer's numbers.
      if (st.seq > *last_status_seq + 1) ack_statuses_missed += st.seq - *last_status_seq - 1;
      last_status_seq = st.seq;
      if (st.reference_request_id == ref.request_id) ack_step = st.step;
      if (st.rejected_request_id == ref.request_id) {
        std::cerr << "divectl: the autopilot rejected the request: " << node::sanitized(st.last_reject_reason) << '\n';
        return kUsage;
      }
    }
  }
  if (!ack_step) {
    std::cerr << "divectl: the autopilot did not acknowledge the request within " << cfg.cli.discovery_timeout_s << " s\n";
    return kNoAutopilot;
  }
  status_reader.reset();  // not needed further: a --wait of minutes would only fill its history
  // Flushed: whoever waits on this line (an operator behind a pipe, a script) learns of the acknowledgement now.
  if (!a.json)
    std::cout << "requested depth " << target_m << " m (" << target_m * node::kFtPerM
              << " ft), acknowledged by the autopilot at step " << *ack_step << std::endl;
  if (!a.wait) return kOk;
  // Metrics in the paper's units (ft, deg) from the state stream, time from the acknowledged step.
  const double target_ft = target_m * node::kFtPerM;
  sim::MetricsAccumulator metrics(target_ft, cfg.cli.settle_band, 90.0);
  dds::WaitSet ws(s.participant);
  dds::ReadCondition ready(state_reader);
  ws.attach(ready);
  dds::ShutdownSignal shutdown(ws);
  std::optional<double> t0;
  double last_outside = 0.0, now_sim = 0.0;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.timeout_s));
  auto last_print = Clock::now();
  const double band_ft = std::max(cfg.cli.settle_band * std::abs(target_ft), cfg.cli.settle_band_min_m * node::kFtPerM);
  // A reader that falls further behind than its history (divectl_state in qos.yaml) loses states: their
  // sequence numbers show the gap. Ts and the peaks would then be figures of a partial record, so none are
  // given: the measurement ends at once with kIncomplete.
  std::optional<std::uint64_t> last_seq, last_step;
  std::uint64_t missed = 0;
  std::uint64_t first_missed_step = 0;
  const auto add_state = [&](const dive_VehicleState& st) {
    if (t0 && last_seq && st.seq > *last_seq + 1) {
      if (missed == 0) first_missed_step = *last_step + 1;
      missed += st.seq - *last_seq - 1;
    }
    last_seq = st.seq;
    if (!t0) {
      if (st.step < *ack_step) return;  // flown before the request took effect
      if (st.step > *ack_step) {
        first_missed_step = *ack_step;
        missed += st.step - *ack_step;
      }
      t0 = st.sim_time_s;
    } else if (st.step <= *last_step) {
      return;  // a lockstep plant's republished step (same state, a new sample)
    }
    last_step = st.step;
    now_sim = st.sim_time_s;
    const double t = st.sim_time_s - *t0, h_ft = st.depth_m * node::kFtPerM;
    metrics.add(t, h_ft, target_ft, st.pitch_rad * kDegPerRad, st.bow_applied_rad * kDegPerRad,
                st.stern_applied_rad * kDegPerRad);
    if (std::abs(h_ft - target_ft) > band_ft) last_outside = t;
  };
  const auto incomplete = [&] {
    if (a.json)
      std::cout << nlohmann::json{{"settled", false}, {"complete", false}, {"target_depth_m", target_m},
                                  {"states_missed", missed}, {"first_missed_step", first_missed_step},
                                  {"states_refused", states_refused}, {"ack_statuses_missed", ack_statuses_missed}}.dump()
                << '\n';
    if (ack_statuses_missed > 0)
      std::cerr << "divectl: " << ack_statuses_missed << " autopilot statuses before the acknowledgement were not "
                << "received: the manoeuvre's first step is unknown\n";
    if (missed > 0)
      std::cerr << "divectl: " << missed << " states from step " << first_missed_step << " on were not received "
                << "(the reader fell behind the plant)\n";
    if (states_refused > 0)
      std::cerr << "divectl: " << states_refused << " states were refused (first at " << first_refusal << ")\n";
    std::cerr << "divectl: measurement incomplete: no settling time or peaks (the vehicle still flies to "
              << target_m << " m)\n";
    return kIncomplete;
  };
  if (ack_statuses_missed > 0) return incomplete();
  for (const auto& st : since_request) add_state(st);
  since_request.clear();
  if (missed > 0 || states_refused > 0) return incomplete();
  while (Clock::now() < deadline && !shutdown.requested()) {
    ws.wait(std::chrono::milliseconds(200));
    keep_states();
    for (const auto& st : since_request) add_state(st);
    since_request.clear();
    if (missed > 0 || states_refused > 0) return incomplete();
    const double t = t0 ? now_sim - *t0 : 0.0;
    if (t0 && t - last_outside >= cfg.cli.settle_hold_s) {
      const auto m = metrics.finish(t, cfg.cli.settle_hold_s);
      if (a.json) {
        std::cout << nlohmann::json{{"settled", true}, {"complete", true}, {"settling_time_s", m.settling_time_s},
                                    {"max_bow_deg", m.max_bow_deg}, {"max_stern_deg", m.max_stern_deg},
                                    {"max_pitch_deg", m.max_pitch_deg}, {"final_depth_m", m.final_depth_ft * node::kMPerFt},
                                    {"target_depth_m", target_m}, {"start_step", *ack_step}, {"states_missed", missed},
                                    {"ack_statuses_missed", ack_statuses_missed}}.dump()
                  << '\n';
      } else {
        std::printf("settled at %.2f m after %.1f s (max bow %.3f deg, stern %.3f deg, pitch %.4f deg)\n",
                    m.final_depth_ft * node::kMPerFt, m.settling_time_s, m.max_bow_deg, m.max_stern_deg,
                    m.max_pitch_deg);
      }
      return kOk;
    }
    if (!a.json && Clock::now() - last_print > std::chrono::seconds(1)) {
      last_print = Clock::now();
      const auto m = metrics.finish(t, 0.0);
      std::printf("t %7.1f s  depth %8.3f m  error %+8.3f m  inside band for %5.1f / %.0f s\n", t,
                  m.final_depth_ft * node::kMPerFt, (m.final_depth_ft - target_ft) * node::kMPerFt,
                  t - last_outside, cfg.cli.settle_hold_s);
      std::fflush(stdout);
    }
  }
  std::cerr << "divectl: not settled within " << a.timeout_s << " s\n";
  return kTimedOut;
}


}  // namespace dive::divectl
