// divectl status (one snapshot of every status topic) and divectl resume (the operator's acknowledgement).
#include <chrono>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "commands.hpp"
#include "node/vehicle_grant.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "node/credential_expiry.hpp"
#include "node/wire.hpp"
#include "output.hpp"
#include "session.hpp"

namespace dive::divectl {
namespace {

// The newest sample of a transient-local topic that `keep` accepts. A late joiner's history (up to the
// topic's depth) can arrive in more than one burst, oldest first; taking only what the first wake-up
// delivered once reported the watchdog's start-up NOMINAL while it had since been through BACKUP and
// back (failover_kill_and_restart under load). So: take until the history has been quiet for
// `quiet`, at most `cap` in all, and keep the newest by its writer's stamp, not by arrival.
template <typename T, typename Keep>
std::optional<T> newest_in_history(const dds::Reader<T>& reader, Keep keep, std::chrono::milliseconds first,
                                   std::chrono::milliseconds quiet, std::chrono::milliseconds cap) {
  std::optional<T> newest;
  if (!reader.wait_for_data(first)) return newest;
  const auto give_up = std::chrono::steady_clock::now() + cap;
  do {
    for (const auto& x : reader.take(64))
      if (keep(x) && (!newest || x.stamp_ns >= newest->stamp_ns)) newest = x;
  } while (std::chrono::steady_clock::now() < give_up && reader.wait_for_data(quiet));
  return newest;
}

constexpr std::chrono::milliseconds kHistoryFirst{500}, kHistoryQuiet{100}, kHistoryCap{1000};

// The newest sample of `vehicle` on a periodic topic: waits up to `wait` for the first one of it (other
// vehicles' samples do not end the wait), then takes what else is there and keeps the newest.
template <typename T>
std::optional<T> newest_of_vehicle(const dds::Reader<T>& reader, const std::string& vehicle,
                                   std::chrono::milliseconds wait) {
  constexpr std::size_t kBatch = 256;
  std::optional<T> newest;
  const auto give_up = std::chrono::steady_clock::now() + wait;
  while (true) {
    for (auto batch = reader.take(kBatch); !batch.empty(); batch = reader.take(kBatch)) {
      for (const auto& x : batch)
        if (node::sanitized(x.vehicle_id) == vehicle) newest = x;
      if (batch.size() < kBatch) break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (newest || now >= give_up) return newest;
    reader.wait_for_data(std::chrono::duration_cast<std::chrono::milliseconds>(give_up - now));
  }
}

constexpr std::chrono::milliseconds kLiveWait{2000};

// What this divectl runs as, and how long its certificate has left (node/credential_expiry.hpp).
nlohmann::json identity_json(const node::SecurityIdentity& id) {
  const auto expiry = node::judge_expiry(id, std::time(nullptr));
  if (id.insecure) return {{"insecure", true}, {"text", expiry.text}};
  return {{"insecure", false},
          {"enclave", id.enclave},
          {"expires", node::utc_iso8601(id.not_after_unix_s)},
          {"days_left", expiry.days_left},
          {"warning", expiry.warning},
          {"text", expiry.text}};
}

}  // namespace

int status_command(const node::CommonOptions& o, bool json) {
  Session s(o);
  auto status_topic = dds::make_topic<dive_AutopilotStatus>(s.participant, s.qos);
  dds::Reader<dive_AutopilotStatus> status_reader(s.participant, status_topic,
                                                 dds::profile_for<dive_AutopilotStatus>(s.qos));
  auto event_topic = dds::make_topic<dive_SupervisorEvent>(s.participant, s.qos);
  dds::Reader<dive_SupervisorEvent> event_reader(s.participant, event_topic, dds::profile_for<dive_SupervisorEvent>(s.qos));
  // Transient-local, published every plant.status_period_s: the latest is there on discovery.
  auto plant_status_topic = dds::make_topic<dive_PlantStatus>(s.participant, s.qos);
  dds::Reader<dive_PlantStatus> plant_status_reader(s.participant, plant_status_topic,
                                                    dds::profile_for<dive_PlantStatus>(s.qos));
  // Both topics carry every vehicle of the domain: the newest sample of this one, waiting for it.
  const auto state = newest_of_vehicle(s.state_reader, o.vehicle_id, kLiveWait);
  const auto ap = newest_of_vehicle(status_reader, o.vehicle_id, kLiveWait);
  const auto now = dds::wall_clock_ns();
  nlohmann::json j{{"plant", state ? nlohmann::json{{"age_s", (now - state->stamp_ns) * 1e-9}, {"state", state_json(*state)}}
                                   : nlohmann::json(nullptr)}};
  j["autopilot"] = ap ? autopilot_status_json(*ap, now) : nlohmann::json(nullptr);
  // Transient-local: the mode now is the newest event of the watchdog's history, if any.
  const auto ev = newest_in_history(event_reader, [&](const dive_SupervisorEvent& e) {
    return node::invalid_reason(e).empty() && node::sanitized(e.vehicle_id) == o.vehicle_id;
  },
                                    kHistoryFirst, kHistoryQuiet, kHistoryCap);
  j["watchdog"] = ev ? supervisor_event_json(*ev, now) : nlohmann::json(nullptr);
  const auto ps = state ? newest_in_history(  // no plant: do not wait
                              plant_status_reader, [&](const dive_PlantStatus& p) { return node::invalid_reason(p).empty() && node::sanitized(p.vehicle_id) == o.vehicle_id; },
                              kHistoryFirst, kHistoryQuiet, kHistoryCap)
                        : std::nullopt;
  j["plant_status"] = ps ? plant_status_json(*ps, dds::wall_clock_ns()) : nlohmann::json(nullptr);  // taken after `now`
  const auto identity = node::security_identity(o);
  j["identity"] = identity_json(identity);
  // Every party heard from that runs without DDS Security, this divectl included: [] on a secured stack.
  auto insecure = nlohmann::json::array();
  if (identity.insecure) insecure.push_back("divectl");
  if (ps && !ps->secured) insecure.push_back("plant");
  if (ap && !ap->secured) insecure.push_back("autopilot");
  if (ev && !ev->secured) insecure.push_back("watchdog");
  j["insecure"] = insecure;
  if (json) std::cout << j.dump() << '\n';
  else std::cout << j.dump(2) << '\n';
  return ap ? kOk : kNoAutopilot;
}

int resume_command(const node::CommonOptions& o) {
  Session s(o);
  auto topic = dds::make_topic<dive_OperatorRequest>(s.participant, s.qos);
  dds::Writer<dive_OperatorRequest> writer(s.participant, topic,
                                           node::addressed_to(dds::profile_for<dive_OperatorRequest>(s.qos), o.vehicle_id));
  if (!writer.wait_for_readers(1, std::chrono::seconds(5))) {
    std::cerr << "divectl: no watchdog discovered on domain " << o.domain << '\n';
    return kNoAutopilot;
  }
  dive_OperatorRequest r{};
  dds::set_string(r.vehicle_id, o.vehicle_id);
  r.kind = dive_OPERATOR_RESUME;
  r.stamp_ns = dds::wall_clock_ns();
  r.request_id = static_cast<std::uint64_t>(r.stamp_ns);
  r.seq = 1;
  writer.write(r);
  writer.wait_for_acks(std::chrono::seconds(5));
  std::cout << "resume requested\n";
  return kOk;
}

}  // namespace dive::divectl
