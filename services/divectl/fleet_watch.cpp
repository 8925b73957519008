// divectl watch --fleet: every vehicle on the domain (or those of --vehicles), one row each, from the
// five per-vehicle topics; the counting is FleetTally's (fleet_tally.hpp), this file is the DDS edge.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/waitset.hpp"
#include "fleet_report.hpp"
#include "node/vehicle_dds.hpp"

namespace dive::divectl {
namespace {

using Clock = std::chrono::steady_clock;
// How often the readers are drained: one 50 Hz period, so the tally is never more than a step behind
// and a take carries a batch (a 50-vehicle fleet: ~150 samples per drain) instead of one sample.
constexpr std::chrono::milliseconds kDrainPeriod{20};

// divectl must not lose samples to its own reader history (a loss there would read as a loss on the
// wire): keep every sample until taken, as dive-record does. Everything else is the topic's profile.
dds::QosProfile keep_all(dds::QosProfile p) {
  p.history = dds::History::KeepAll;
  return p;
}

// A reader that takes into buffers it owns, reused for every take, and hands each valid sample with
// its writer to a callback. A failed take is counted and the watch goes on.
template <dds::FlatSample T>
class TallyReader final : public dds::Reader<T> {
 public:
  static constexpr std::size_t kBatch = 256;
  TallyReader(const dds::Participant& p, const dds::Topic<T>& topic, const dds::QosProfile& profile)
      : dds::Reader<T>(p, topic, keep_all(profile)), data_(kBatch), ptrs_(kBatch) {
    for (std::size_t i = 0; i < kBatch; ++i) ptrs_[i] = &data_[i];
    infos_.reserve(kBatch);
  }
  // Takes until the reader is empty; returns the number of samples taken.
  template <typename F>
  std::size_t drain(F&& on_sample) {
    std::size_t total = 0;
    while (true) {
      const dds_return_t n = this->try_fetch(true, ptrs_.data(), infos_, kBatch);
      if (n < 0) {
        ++take_errors_;
        return total;
      }
      for (dds_return_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (infos_[k].valid_data) on_sample(data_[k], infos_[k].publication_handle);
      }
      total += static_cast<std::size_t>(n);
      if (static_cast<std::size_t>(n) < kBatch) return total;
    }
  }
  [[nodiscard]] std::uint64_t take_errors() const noexcept { return take_errors_; }

 private:
  std::vector<T> data_;
  std::vector<void*> ptrs_;
  std::vector<dds::SampleInfo> infos_;
  std::uint64_t take_errors_ = 0;
};

// What the readers themselves report: DDS-level losses (SAMPLE_LOST: on the command topic these are
// mostly the non-owner's commands, dropped by exclusive ownership by design) and this reader's
// deadline misses (per instance; a vehicle whose plant stops adds one).
template <typename R>
nlohmann::json reader_json(const R& r) {
  return {{"sample_lost", r.sample_lost().total_count}, {"deadline_missed", r.requested_deadline_missed().total_count},
          {"take_errors", r.take_errors()}};
}

}  // namespace

int fleet_watch_command(const node::CommonOptions& o, const WatchArgs& a) {
  node::VehicleDds d(o);
  auto plant_status_topic = dds::make_topic<dive_PlantStatus>(d.participant, d.qos);
  TallyReader<dive_VehicleState> states(d.participant, d.state, dds::profile_for<dive_VehicleState>(d.qos));
  TallyReader<dive_HydroplaneCommand> commands(d.participant, d.command, dds::find_profile(d.qos, "command_observer"));
  TallyReader<dive_AutopilotStatus> statuses(d.participant, d.status, dds::profile_for<dive_AutopilotStatus>(d.qos));
  TallyReader<dive_SupervisorEvent> events(d.participant, d.event, dds::profile_for<dive_SupervisorEvent>(d.qos));
  TallyReader<dive_PlantStatus> plant_statuses(d.participant, plant_status_topic,
                                               dds::profile_for<dive_PlantStatus>(d.qos));
  FleetTally tally(a.only_vehicles, dds::wall_clock_ns());
  // The waitset holds only the shutdown guard: the readers are drained every kDrainPeriod, not on each
  // sample's arrival (KEEP_ALL holds what arrives meanwhile). Woken per sample, the watch of 9 vehicles
  // cost 5.2 % of a core, mostly five takes per wake for one sample each.
  dds::WaitSet ws(d.participant);
  dds::ShutdownSignal shutdown(ws);
  auto drain_all = [&] {
    states.drain([&](const dive_VehicleState& s, std::uint64_t w) { tally.on_state(s, w); });
    commands.drain([&](const dive_HydroplaneCommand& c, std::uint64_t w) { tally.on_command(c, w); });
    statuses.drain([&](const dive_AutopilotStatus& s, std::uint64_t w) { tally.on_status(s, w); });
    events.drain([&](const dive_SupervisorEvent& e, std::uint64_t w) { tally.on_event(e, w); });
    plant_statuses.drain([&](const dive_PlantStatus& p, std::uint64_t w) { tally.on_plant_status(p, w); });
  };
  auto report = [&](double window_s) {
    auto j = fleet_json(tally, window_s);
    j["totals"]["readers"] = {{"state", reader_json(states)}, {"command", reader_json(commands)},
                              {"autopilot_status", reader_json(statuses)}, {"supervisor_event", reader_json(events)},
                              {"plant_status", reader_json(plant_statuses)}};
    return j;
  };
  const bool table_on_tty = !a.json && isatty(STDOUT_FILENO) == 1;
  const auto start = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / a.rate_hz));
  const auto stop_at = a.duration_s > 0
                           ? start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.duration_s))
                           : Clock::time_point::max();
  auto window_start = start, next_refresh = start + period;
  while (!shutdown.requested()) {
    const auto now = Clock::now();
    if (now >= stop_at) break;
    const auto wake = std::min({next_refresh, stop_at, now + kDrainPeriod});
    ws.wait(std::chrono::duration_cast<dds::Duration>(std::max(wake - now, Clock::duration::zero())));
    drain_all();
    if (Clock::now() < next_refresh) continue;
    const double window_s = std::chrono::duration<double>(Clock::now() - window_start).count();
    // With --duration-s and --json only the final object is printed (one document to parse).
    if (a.json && a.duration_s <= 0) {
      std::cout << report(window_s).dump() << std::endl;
    } else if (!a.json) {
      if (table_on_tty) std::fputs("\x1b[H\x1b[2J", stdout);  // redraw in place on a terminal
      else std::fputc('\n', stdout);
      print_fleet_table(stdout, tally, window_s);
    }
    tally.reset_windows();
    window_start = Clock::now();
    next_refresh += period;
    if (next_refresh < window_start) next_refresh = window_start + period;  // a slow print: no catch-up burst
    if (a.once) break;
  }
  drain_all();  // what arrived up to the end counts
  if (a.duration_s > 0) {
    if (a.json) std::cout << report(0.0).dump() << std::endl;
    else {
      std::fputs("\nfinal (state_hz over the whole watch):\n", stdout);
      print_fleet_table(stdout, tally, 0.0);
    }
  }
  // Exit 3 when a vehicle never sent a state (with --vehicles: any listed one; else: none seen at all).
  bool all_heard = !tally.vehicles().empty();
  for (const auto& [id, v] : tally.vehicles()) all_heard = all_heard && v.valid_states > 0;
  return all_heard ? kOk : kNoAutopilot;
}

}  // namespace dive::divectl
