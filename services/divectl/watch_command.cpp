// divectl watch: the vehicle state at a rate, with the watchdog's mode and the plant's command source.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "model/units.hpp"
#include "node/wire.hpp"
#include "output.hpp"
#include "session.hpp"
#include "supervision/mode.hpp"

namespace dive::divectl {

using Clock = std::chrono::steady_clock;
using model::kDegPerRad;
constexpr std::size_t kTakeBatch = 256;

int watch_command(const node::CommonOptions& o, const WatchArgs& a) {
  Session s(o);
  auto event_topic = dds::make_topic<dive_SupervisorEvent>(s.participant, s.qos);
  dds::Reader<dive_SupervisorEvent> event_reader(s.participant, event_topic, dds::profile_for<dive_SupervisorEvent>(s.qos));
  // Who the plant actually follows, beside who the watchdog says drives: the two must agree.
  auto plant_status_topic = dds::make_topic<dive_PlantStatus>(s.participant, s.qos);
  dds::Reader<dive_PlantStatus> plant_status_reader(s.participant, plant_status_topic,
                                                    dds::profile_for<dive_PlantStatus>(s.qos));
  // --autopilot: the autopilot's own view (its step, mission, control), for a runner acting at a plant's
  // hold point. Only then: every matched reader of the status costs the autopilot a send per step.
  std::optional<dds::Topic<dive_AutopilotStatus>> autopilot_status_topic;
  std::optional<dds::Reader<dive_AutopilotStatus>> autopilot_status_reader;
  if (a.autopilot) {
    autopilot_status_topic.emplace(dds::make_topic<dive_AutopilotStatus>(s.participant, s.qos));
    autopilot_status_reader.emplace(s.participant, *autopilot_status_topic, dds::profile_for<dive_AutopilotStatus>(s.qos));
  }
  dds::WaitSet ws(s.participant);
  dds::ReadCondition ready(s.state_reader), event_ready(event_reader);
  ws.attach(ready);
  ws.attach(event_ready);
  dds::ShutdownSignal shutdown(ws);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
  auto next = Clock::now();
  std::string mode = "-", source = "-";
  bool plant_holding = false;
  std::uint32_t plant_watchdog_writers = 0;
  std::optional<dive_AutopilotStatus> autopilot;
  // DDS Security as each side reports it (nullopt: not heard yet). An insecure stack is said once per change.
  std::optional<bool> plant_secured, watchdog_secured;
  const auto say_security = [&a](const char* who, std::optional<bool>& known, bool secured) {
    if (known == secured) return;
    known = secured;
    if (!a.json && !secured)
      std::printf("-- INSECURE: the %s runs without DDS Security: any process on the network can read and command\n",
                  who);
  };
  if (!a.json && !s.participant.secure()) std::printf("-- INSECURE: this divectl runs without DDS Security\n");
  if (!a.json)
    std::printf("%10s %10s %10s %10s %10s %10s %8s %8s\n", "sim_s", "depth_m", "pitch_deg", "rate_mps", "bow_deg",
                "stern_deg", "mode", "source");
  while (!shutdown.requested()) {
    ws.wait(std::chrono::milliseconds(500));
    for (const auto& e : event_reader.take()) {
      if (node::sanitized(e.vehicle_id) != o.vehicle_id || !node::invalid_reason(e).empty()) continue;
      mode = supervision::mode_name(e.mode);
      say_security("watchdog", watchdog_secured, e.secured);
      if (!a.json)
        std::printf("-- watchdog: %s (%s) %s\n", mode.c_str(), supervision::reason_name(e.reason).c_str(),
                    node::sanitized(e.detail).c_str());
    }
    for (const auto& p : plant_status_reader.take())
      if (node::sanitized(p.vehicle_id) == o.vehicle_id) {
        source = node::sanitized(p.command_source);
        plant_holding = p.holding;
        plant_watchdog_writers = p.watchdog_writers;
        say_security("plant", plant_secured, p.secured);
      }
    if (autopilot_status_reader)
      for (auto batch = autopilot_status_reader->take(kTakeBatch); !batch.empty();
           batch = autopilot_status_reader->take(kTakeBatch)) {
        for (const auto& ap : batch)
          if (node::sanitized(ap.vehicle_id) == o.vehicle_id) autopilot = ap;
        if (batch.size() < kTakeBatch) break;
      }
    // The topic carries every vehicle of the domain: the newest state of this one.
    std::optional<dive_VehicleState> latest;
    for (auto batch = s.state_reader.take(kTakeBatch); !batch.empty(); batch = s.state_reader.take(kTakeBatch)) {
      for (const auto& st : batch)
        if (node::sanitized(st.vehicle_id) == o.vehicle_id) latest = st;
      if (batch.size() < kTakeBatch) break;
    }
    if (!latest || Clock::now() < next) continue;
    next = Clock::now() + period;
    const auto& st = *latest;
    if (a.json) {
      auto j = state_json(st);
      j["mode"] = mode;
      j["command_source"] = source;
      j["plant_holding"] = plant_holding;
      j["plant_watchdog_writers"] = plant_watchdog_writers;
      j["secured"] = s.participant.secure();
      if (plant_secured) j["plant_secured"] = *plant_secured;
      if (watchdog_secured) j["watchdog_secured"] = *watchdog_secured;
      if (autopilot) {
        j["autopilot_step"] = autopilot->step;
        j["autopilot_has_mission"] = autopilot->has_mission;
        j["autopilot_request_id"] = autopilot->reference_request_id;
        j["autopilot_in_control"] = autopilot->in_control;
        j["autopilot_secured"] = autopilot->secured;
      }
      j["stamp_ns"] = st.stamp_ns;
      std::cout << j.dump() << std::endl;
    } else {
      std::printf("%10.2f %10.3f %10.4f %10.4f %10.3f %10.3f %8s %8s\n", st.sim_time_s, st.depth_m,
                  st.pitch_rad * kDegPerRad, st.depth_rate_mps, st.bow_applied_rad * kDegPerRad,
                  st.stern_applied_rad * kDegPerRad, mode.c_str(), source.c_str());
    }
    std::fflush(stdout);
    if (a.once) return kOk;
  }
  return kOk;
}


}  // namespace dive::divectl
