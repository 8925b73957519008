// divectl depth: request a depth, wait for the autopilot's acknowledgement, optionally until settled.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
  dds::Reader<dive_AutopilotStatus> status_reader(s.participant, status_topic,
                                                 dds::profile_for<dive_AutopilotStatus>(s.qos));
  (void)s.state_reader.take_latest();  // only states after the request count (all of them, any vehicle)
  dive_DepthReference ref{};
  dds::set_string(ref.vehicle_id, o.vehicle_id);
  ref.stamp_ns = dds::wall_clock_ns();
  ref.request_id = static_cast<std::uint64_t>(ref.stamp_ns);
  ref.seq = 1;
  ref.target_depth_m = target_m;
  writer.write(ref);
  // Other readers (watchdog, recorder) may match first: only the autopilot's status echoing this
  // request id proves it was received, so the writer (and its transient-local copy) stays until then.
  bool acknowledged = false;
  const auto ack_deadline = Clock::now() + discovery;
  while (!acknowledged && Clock::now() < ack_deadline) {
    status_reader.wait_for_data(std::chrono::milliseconds(100));
    for (const auto& st : status_reader.take(256)) {
      if (node::sanitized(st.vehicle_id) != o.vehicle_id) continue;
      if (st.reference_request_id == ref.request_id) acknowledged = true;
      if (st.rejected_request_id == ref.request_id) {
        std::cerr << "divectl: the autopilot rejected the request: " << node::sanitized(st.last_reject_reason) << '\n';
        return kUsage;
      }
    }
  }
  if (!acknowledged) {
    std::cerr << "divectl: the autopilot did not acknowledge the request within " << cfg.cli.discovery_timeout_s << " s\n";
    return kNoAutopilot;
  }
  if (!a.json) std::cout << "requested depth " << target_m << " m (" << target_m * node::kFtPerM << " ft)\n";
  if (!a.wait) return kOk;
  // Metrics in the paper's units (ft, deg) from the state stream, time from the first state after the request.
  const double target_ft = target_m * node::kFtPerM;
  sim::MetricsAccumulator metrics(target_ft, cfg.cli.settle_band, 90.0);
  dds::WaitSet ws(s.participant);
  dds::ReadCondition ready(s.state_reader);
  ws.attach(ready);
  dds::ShutdownSignal shutdown(ws);
  std::optional<double> t0;
  double last_outside = 0.0, now_sim = 0.0;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.timeout_s));
  auto last_print = Clock::now();
  const double band_ft = std::max(cfg.cli.settle_band * std::abs(target_ft), cfg.cli.settle_band_min_m * node::kFtPerM);
  while (Clock::now() < deadline && !shutdown.requested()) {
    ws.wait(std::chrono::milliseconds(200));
    for (const auto& st : s.state_reader.take(256)) {
      if (node::sanitized(st.vehicle_id) != o.vehicle_id) continue;
      if (!t0) t0 = st.sim_time_s;
      if (st.sim_time_s < now_sim) continue;  // a republished step
      now_sim = st.sim_time_s;
      const double t = st.sim_time_s - *t0, h_ft = st.depth_m * node::kFtPerM;
      metrics.add(t, h_ft, target_ft, st.pitch_rad * kDegPerRad, st.bow_applied_rad * kDegPerRad,
                  st.stern_applied_rad * kDegPerRad);
      if (std::abs(h_ft - target_ft) > band_ft) last_outside = t;
    }
    const double t = t0 ? now_sim - *t0 : 0.0;
    if (t0 && t - last_outside >= cfg.cli.settle_hold_s) {
      const auto m = metrics.finish(t, cfg.cli.settle_hold_s);
      if (a.json) {
        std::cout << nlohmann::json{{"settled", true}, {"settling_time_s", m.settling_time_s},
                                    {"max_bow_deg", m.max_bow_deg}, {"max_stern_deg", m.max_stern_deg},
                                    {"max_pitch_deg", m.max_pitch_deg}, {"final_depth_m", m.final_depth_ft * node::kMPerFt},
                                    {"target_depth_m", target_m}}.dump()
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
