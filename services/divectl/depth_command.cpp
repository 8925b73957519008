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
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "model/units.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "session.hpp"
#include "sim/metrics.hpp"

namespace dive::divectl {

// States kept while waiting for the acknowledgement: 65 536 (22 min at 50 Hz, ~13 MB), not a DDS depth.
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
  auto ref_topic = dds::make_topic<dive_DepthReference>(s.participant, s.qos);
  dds::Writer<dive_DepthReference> writer(s.participant, ref_topic, dds::profile_for<dive_DepthReference>(s.qos));
  const auto discovery = std::chrono::duration_cast<dds::Duration>(
      std::chrono::duration<double>(cfg.cli.discovery_timeout_s));
  if (!writer.wait_for_readers(1, discovery)) {
    std::cerr << "divectl: no autopilot discovered on domain " << o.domain << " within "
              << cfg.cli.discovery_timeout_s << " s\n";
    return kNoAutopilot;
  }
  auto status_topic = dds::make_topic<dive_AutopilotStatus>(s.participant, s.qos);
  // As deep as the autopilot's status writer history, as the states below: a reader of 32 that falls
  // behind a lockstep plant could lose the first acknowledging status (gaps counted in ack_statuses_missed).
  // The CI failure of 2026-12-17 (Ts 117.78 s) was the state queue below, not this reader.
  auto deep_status = dds::profile_for<dive_AutopilotStatus>(s.qos);
  deep_status.history_depth = std::max(deep_status.history_depth, deep_status.writer_history_depth);
  dds::Reader<dive_AutopilotStatus> status_reader(s.participant, status_topic, deep_status);
  // The manoeuvre starts at the state the autopilot first answered with this request (its status's
  // step), which a lockstep plant may publish many steps before the acknowledgement reaches us: the
  // states are kept from before the request, in a reader as deep as the plant's writer history (what
  // the plant itself keeps for a lagging reader), and the metrics start at that step, not at the first
  // state read after the acknowledgement (which shortened Ts by the acknowledgement's latency).
  auto deep_profile = dds::profile_for<dive_VehicleState>(s.qos);
  deep_profile.history_depth = std::max(deep_profile.history_depth, deep_profile.writer_history_depth);
  const dds::Reader<dive_VehicleState> state_reader(s.participant, s.state_topic, deep_profile);
  std::deque<dive_VehicleState> since_request;  // this vehicle's states, oldest first
  const auto keep_states = [&] {
    for (auto batch = state_reader.take(256); !batch.empty(); batch = state_reader.take(256))
      for (const auto& st : batch) {
        if (node::sanitized(st.vehicle_id) != o.vehicle_id) continue;
        since_request.push_back(st);
        // Bounded, but far beyond the reader's depth: until the acknowledgement is read the start step is
        // unknown, and a lockstep plant under ASan may run more than 1024 steps past it before divectl reads it.
        if (since_request.size() > kStatesKeptBeforeAck) since_request.pop_front();
      }
  };
  dive_DepthReference ref{};
  dds::set_string(ref.vehicle_id, o.vehicle_id);
  ref.stamp_ns = dds::wall_clock_ns();
  ref.request_id = static_cast<std::uint64_t>(ref.stamp_ns);
  ref.seq = 1;
  ref.target_depth_m = target_m;
  writer.write(ref);
  // Other readers (watchdog, recorder) may match first: only the autopilot's status echoing this
  // request id proves it was received, so the writer (and its transient-local copy) stays until then.
  std::optional<std::uint64_t> ack_step;
  // Statuses lost before the acknowledging one (sequence gaps; 1 if the first status read already
  // acknowledges: an earlier one may be missing): the start step is then a late bound, said as such.
  std::optional<std::uint64_t> last_status_seq;
  std::uint64_t ack_statuses_missed = 0;
  const auto ack_deadline = Clock::now() + discovery;
  while (!ack_step && Clock::now() < ack_deadline) {
    status_reader.wait_for_data(std::chrono::milliseconds(100));
    keep_states();
    for (const auto& st : status_reader.take(256)) {
      if (node::sanitized(st.vehicle_id) != o.vehicle_id) continue;
      if (st.reference_request_id == ref.request_id && !ack_step) {
        ack_step = st.step;
        if (!last_status_seq) ack_statuses_missed = 1;
        else if (st.seq > *last_status_seq + 1) ack_statuses_missed = st.seq - *last_status_seq - 1;
      }
      if (!ack_step) last_status_seq = st.seq;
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
  if (!a.json) std::cout << "requested depth " << target_m << " m (" << target_m * node::kFtPerM << " ft)\n";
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
  // A reader that falls further behind than the plant's writer history (a lockstep plant on a loaded
  // machine steps far faster than real time) loses states: their sequence numbers show the gap, and the
  // metrics are then bounds (a missed excursion can only make Ts and the maxima larger), said as such.
  std::optional<std::uint64_t> last_seq;
  std::uint64_t missed = 0;
  const auto add_state = [&](const dive_VehicleState& st) {
    if (t0 && last_seq && st.seq > *last_seq + 1) missed += st.seq - *last_seq - 1;
    last_seq = st.seq;
    if (!t0) {
      if (st.step < *ack_step) return;  // flown before the request took effect
      if (st.step > *ack_step) {
        std::cerr << "divectl: states " << *ack_step << ".." << st.step - 1
                  << " were not received: the metrics start late\n";
        missed += st.step - *ack_step;  // a late start only shortens Ts: the result is a bound
      }
      t0 = st.sim_time_s;
    }
    if (st.sim_time_s < now_sim) return;  // a republished step
    now_sim = st.sim_time_s;
    const double t = st.sim_time_s - *t0, h_ft = st.depth_m * node::kFtPerM;
    metrics.add(t, h_ft, target_ft, st.pitch_rad * kDegPerRad, st.bow_applied_rad * kDegPerRad,
                st.stern_applied_rad * kDegPerRad);
    if (std::abs(h_ft - target_ft) > band_ft) last_outside = t;
  };
  for (const auto& st : since_request) add_state(st);
  since_request.clear();
  while (Clock::now() < deadline && !shutdown.requested()) {
    ws.wait(std::chrono::milliseconds(200));
    keep_states();
    for (const auto& st : since_request) add_state(st);
    since_request.clear();
    const double t = t0 ? now_sim - *t0 : 0.0;
    if (t0 && t - last_outside >= cfg.cli.settle_hold_s) {
      const auto m = metrics.finish(t, cfg.cli.settle_hold_s);
      if (a.json) {
        std::cout << nlohmann::json{{"settled", true}, {"settling_time_s", m.settling_time_s},
                                    {"max_bow_deg", m.max_bow_deg}, {"max_stern_deg", m.max_stern_deg},
                                    {"max_pitch_deg", m.max_pitch_deg}, {"final_depth_m", m.final_depth_ft * node::kMPerFt},
                                    {"target_depth_m", target_m}, {"states_missed", missed},
                                    {"ack_statuses_missed", ack_statuses_missed}}.dump()
                  << '\n';
      } else {
        std::printf("settled at %.2f m after %.1f s (max bow %.3f deg, stern %.3f deg, pitch %.4f deg)\n",
                    m.final_depth_ft * node::kMPerFt, m.settling_time_s, m.max_bow_deg, m.max_stern_deg,
                    m.max_pitch_deg);
      }
      if (ack_statuses_missed > 0)
        std::cerr << "divectl: " << ack_statuses_missed << " autopilot statuses before the acknowledgement were not "
                  << "received: the start may be late, the settling time is a lower bound\n";
      if (missed > 0)
        std::cerr << "divectl: " << missed << " states were not received (the reader fell behind the plant): the "
                  << "settling time and maxima are lower bounds\n";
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
