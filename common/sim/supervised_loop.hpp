#pragma once
// One supervised scenario in one process: the World (dive-plant), the DepthAutopilot (dive-autopilot) and
// the watchdog's logic (BatchWatchdog, the lane of dive-watchdog) stepped in the order a lockstep run
// exchanges their samples, without DDS. Deterministic per seed; for Monte-Carlo campaigns
// (dive-sim campaign, docs/campaign.md) where the question is how often the watchdog must take the planes
// from the law, not whether DDS delivers them (the lockstep campaign, tools/dive-soak campaign, does that).
// Pure: parameters in, figures out; no DDS, clock, file or log.
#include <array>
#include <cstdint>
#include <vector>

#include "control/backup_controller.hpp"
#include "control/sample_clock.hpp"
#include "sim/closed_loop.hpp"
#include "supervision/supervisor.hpp"

namespace dive::sim {

struct DepthCommand {
  double at_s = 0.0;     // simulated time the depth is asked for
  double depth_m = 0.0;
};

// A fault forced on the law's output from fault_at_s on (unit tests of the supervision): the autopilot's
// command and status become non-finite (healthy false), or freeze at their value at fault_at_s.
enum class LawFault { None, NonFinite, Frozen };

struct SupervisedScenario {  // a soak profile's part that a batch run flies (config/profiles/*.yaml)
  double initial_depth_m = 0.0;
  std::vector<DepthCommand> commands;  // in time order
  double sea_scale = 0.0;              // disturbance scale (x the paper's Table 5 1x)
  std::uint64_t seed = 1;              // disturbance seed
  double duration_s = 600.0;
  double settle_after_s = 200.0;       // settled error: |h - target| from this long after each command
  LawFault fault = LawFault::None;
  double fault_at_s = 0.0;
};

// services.yaml settings the loop needs (the services' own loader needs DDS: config/supervised_config.hpp).
struct SupervisedServices {
  double plant_step_s = 0.02;             // 1 / plant.rate_hz
  model::PlaneAngles safe;                // plant.safe_bow_deg / safe_stern_deg (rad)
  double max_depth_rate_mps = 0.25;       // autopilot.max_depth_rate_mps: the rate a command carrying 0 flies at
  control::SampleClockParams clock;       // autopilot.min_dt_s / max_dt_s
};

struct SupervisedSetup {
  SimConfig sim;                           // plant.yaml, autopilot.yaml (sea scale and seed: the scenario's)
  supervision::SupervisorParams supervisor;  // watchdog.yaml
  control::BackupParams backup;              // watchdog.yaml backup
  SupervisedServices services;
};

struct ModeChange {
  double time_s = 0.0;
  supervision::Mode mode = supervision::Mode::Backup;
  supervision::Reason reason = supervision::Reason::None;
};

struct SupervisedResult {
  bool handed_over = false;        // the law got the planes after start-up (start_in_backup, recovery_s)
  double handover_s = -1.0;        // when (< 0: never)
  bool fell_back = false;          // left NOMINAL (to BACKUP or SAFE) after the hand-over
  double first_fallback_s = -1.0;
  supervision::Reason first_fallback_reason = supervision::Reason::None;
  std::array<double, 3> time_in_mode_s{};  // by supervision::Mode, start-up included
  double max_settled_error_m = 0.0;  // max |h - target| from settle_after_s after each command
  double max_pitch_deg = 0.0;        // max |theta|
  double max_envelope_error_m = 0.0; // max |h - h_model| the tracking detector saw
  double max_prediction_error = 0.0; // max |x_hat - x| the prediction detector saw
  supervision::Mode final_mode = supervision::Mode::Backup;
  bool finite = true;                // false: the vehicle's state went non-finite and the run stopped
  double simulated_s = 0.0;
  std::vector<ModeChange> changes;   // every transition, start-up's hand-over included
};

SupervisedResult run_supervised(const SupervisedSetup& setup, const SupervisedScenario& scenario);

// |depth - target| of the latest command at time_s once settle_after_s have passed since it, else a
// negative value (not in a settle window): tools/dive/recording.py worst_settled_error, per sample.
[[nodiscard]] double settled_error_m(const std::vector<DepthCommand>& commands, double time_s, double depth_m,
                                     double settle_after_s);

}  // namespace dive::sim
