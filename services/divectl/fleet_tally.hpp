#pragma once
// What `divectl watch --fleet` knows of every vehicle on the domain, built from the samples of the five
// per-vehicle topics as they are taken. Pure: no DDS calls and no clock (the caller passes each sample
// with its writer's publication handle, and wall times where a rate or an age is wanted), so the
// counting is unit-tested without processes (tests/unit/fleet_tally_test.cpp).
//
// Exactness (the 50-vehicle run and the fault-isolation test read these counts):
// - lost samples are sequence gaps per (vehicle, writer) (sequence_tally.hpp): a restarted writer starts
//   a new sequence, a repeated seq is a duplicate, not a gap;
// - the command topic has exclusive ownership: a reader gets only the owner's commands, so when the
//   owner of a vehicle changes the new owner's sequence is measured from its first sample as owner;
// - the SupervisorEvent topic is transient-local: a late joiner first gets the watchdog's last few
//   events (its history), oldest first, and the vehicle's mode is the newest event by its stamp.
// Steady state allocates nothing per sample: a vehicle's entry (and a writer's) is created once, a
// vehicle id is looked up as a string_view, the command source string is assigned only when it changes.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dive.h"
#include "sequence_tally.hpp"

namespace dive::divectl {

struct ModeChange {
  dive_Mode mode;
  dive_Reason reason;
  std::int64_t stamp_ns;  // the event's stamp (watchdog's wall clock)
  std::int64_t since_ns;  // when the mode was entered
  bool before_watch;      // stamped before the watch started: replayed from the watchdog's history
};

struct VehicleTally {
  // SupervisorEvent (watchdog): the newest event by stamp, and every event received.
  std::optional<ModeChange> mode;
  std::vector<ModeChange> mode_changes;  // arrival order, at most FleetTally::kMaxModeChangesKept
  std::uint64_t mode_changes_not_kept = 0;
  SequenceTally events;
  // VehicleState (plant).
  SequenceTally states;
  std::optional<double> depth_m;
  std::int64_t first_state_stamp_ns = 0, last_state_stamp_ns = 0;
  std::uint64_t valid_states = 0;
  std::uint64_t window_states = 0;  // since the last reset_windows(): the displayed rate
  // HydroplaneCommand (autopilot, or the watchdog's backup/override): exclusive ownership.
  SequenceTally commands;
  std::uint64_t command_writer = 0;  // publication handle of the last command's writer (0 = none yet)
  std::uint64_t command_owner_changes = 0;
  // AutopilotStatus (autopilot).
  SequenceTally statuses;
  std::optional<double> target_m;
  bool autopilot_healthy = false;
  // PlantStatus (plant): cumulative counters as the plant reports them.
  SequenceTally plant_statuses;
  bool plant_status_seen = false;
  std::string command_source;
  std::uint64_t plant_overruns = 0, plant_command_timeouts = 0;
  bool plant_command_timed_out = false;
  // Samples of this vehicle with a malformed field (node::invalid_reason / node::finite): their seq is
  // counted (they arrived) but nothing else of them is used.
  std::uint64_t invalid_samples = 0;

  // State samples per second over the stamps of the first and last valid state; nullopt below two.
  [[nodiscard]] std::optional<double> state_rate_hz() const;
};

class FleetTally {
 public:
  // Bounds a flapping watchdog's list (each entry is one event); further events still set the mode.
  static constexpr std::size_t kMaxModeChangesKept = 256;

  // `only` empty: every vehicle seen; else exactly those (listed from the start, even if never heard
  // of), and samples of other vehicles are ignored. `watch_start_ns`: wall clock at subscription.
  FleetTally(const std::vector<std::string>& only, std::int64_t watch_start_ns);

  void on_state(const dive_VehicleState& s, std::uint64_t writer);
  void on_command(const dive_HydroplaneCommand& c, std::uint64_t writer);
  void on_status(const dive_AutopilotStatus& s, std::uint64_t writer);
  void on_event(const dive_SupervisorEvent& e, std::uint64_t writer);
  void on_plant_status(const dive_PlantStatus& p, std::uint64_t writer);
  // Starts a new display window (VehicleTally::window_states).
  void reset_windows();

  using Vehicles = std::map<std::string, VehicleTally, std::less<>>;
  [[nodiscard]] const Vehicles& vehicles() const noexcept { return vehicles_; }
  [[nodiscard]] bool filtered() const noexcept { return filtered_; }
  // Samples of vehicles not watched (with a filter) and samples whose vehicle_id is not a valid id.
  [[nodiscard]] std::uint64_t ignored_samples() const noexcept { return ignored_; }
  [[nodiscard]] std::uint64_t bad_vehicle_id_samples() const noexcept { return bad_id_; }

 private:
  template <std::size_t N>
  VehicleTally* vehicle(const char (&id)[N]);

  Vehicles vehicles_;
  bool filtered_;
  std::int64_t watch_start_ns_;
  std::uint64_t ignored_ = 0, bad_id_ = 0;
};

}  // namespace dive::divectl
