// lockstep_twin: the two halves of the "same autopilot in batch and over DDS" test (issue 11).
//
//   lockstep_twin --config DIR batch --steps N --target-m X [--disturbance S --seed K]
//       flies the case in-process: sim::run_scenario (World + DepthAutopilot, what dive-sim runs) at the
//       plant's step (services.yaml plant.rate_hz), every measured state passed through the wire adapters
//       (node::fill_vehicle_state, node::plant_state_from) exactly as dive-plant sends it and
//       dive-autopilot reads it, the mission as dive-autopilot takes it from a DepthReference of X m.
//   lockstep_twin record [common options] --steps N
//       records the HydroplaneCommands of steps 0..N-1 from a running dive-autopilot over DDS. It waits
//       until the autopilot's command writer is matched and then prints "ready" (start the plant then).
//
// Both print one line per step, "step,bow_rad,stern_rad" with the angles as hexadecimal floats (%a),
// so the two histories compare bit for bit as text. Exit: 0 done, 1 timed out, 2 usage or config.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <utility>

#include "config/config_loader.hpp"
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/waitset.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "reference_gate.hpp"
#include "sim/closed_loop.hpp"
#include "test_program.hpp"

namespace {
namespace dds = dive::dds;
constexpr int kOk = 0, kTimedOut = 1, kUsage = 2;

void print_step(std::uint64_t step, double bow_rad, double stern_rad) {
  std::printf("%llu,%a,%a\n", static_cast<unsigned long long>(step), bow_rad, stern_rad);
}

int batch(const std::string& config_dir, std::uint64_t steps, double target_m, std::optional<double> disturbance,
          std::optional<std::uint64_t> seed) {
  auto cfg = dive::config::load_sim_config(config_dir);
  const auto svc = dive::node::load_service_config(config_dir);
  // As dive-plant sets up its World ...
  if (disturbance) cfg.disturbance.scale = *disturbance;
  if (seed) cfg.disturbance.seed = *seed;
  const double dt_s = 1.0 / svc.plant.rate_hz;
  cfg.scenario.sample_time_s = dt_s;
  cfg.scenario.duration_s = static_cast<double>(steps) * dt_s;
  cfg.scenario.initial_depth_ft = svc.plant.initial_depth_m * dive::node::kFtPerM;
  // ... and as dive-autopilot takes a DepthReference carrying target_m and no rate (0: the default).
  cfg.scenario.target_depth_ft = target_m * dive::node::kFtPerM;
  cfg.scenario.max_depth_rate_ftps =
      dive::autopilot::effective_max_depth_rate_mps(0.0, svc.autopilot) * dive::node::kFtPerM;
  const auto through_the_wire = [&](const dive::model::PlantState& s) {
    dive_VehicleState wire{};
    dive::node::fill_vehicle_state(wire, s, {}, cfg.plant.speed_ftps);
    return dive::node::plant_state_from(wire);
  };
  std::uint64_t step = 0;
  const auto r = dive::sim::run_scenario(
      cfg, [&](const dive::sim::SimSample& s) { print_step(step++, s.command.bow_rad, s.command.stern_rad); },
      through_the_wire);
  return r.steps == static_cast<long>(steps) ? kOk : kTimedOut;
}

int record(const dive::node::CommonOptions& o, std::uint64_t steps, double timeout_s) {
  const auto qos = dds::load_qos_profiles(o.config_dir + "/qos.yaml");
  auto participant = dive::node::make_participant(o, "recorder");
  auto topic = dds::make_topic<dive_HydroplaneCommand>(participant, qos);
  auto profile = dds::profile_for<dive_HydroplaneCommand>(qos);
  profile.history = dds::History::KeepAll;  // a recorder must not lose samples to its own history
  dds::Reader<dive_HydroplaneCommand> reader(participant, topic, profile);
  const auto timeout = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(timeout_s));
  if (!reader.wait_for_writers(1, timeout)) {
    std::fprintf(stderr, "lockstep_twin: no command writer on domain %d\n", o.domain);
    return kTimedOut;
  }
  std::printf("ready\n");
  std::fflush(stdout);
  // A lockstep republish is answered again with the held command: the first answer of a step is kept
  // and every later one must be the same, else the history is not one.
  std::map<std::uint64_t, std::pair<double, double>> by_step;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (by_step.size() < steps && std::chrono::steady_clock::now() < deadline) {
    reader.wait_for_data(std::chrono::milliseconds(200));
    for (const auto& c : reader.take()) {
      if (c.step >= steps) continue;
      const auto [it, fresh] = by_step.try_emplace(c.step, c.bow_rad, c.stern_rad);
      if (!fresh && it->second != std::make_pair(c.bow_rad, c.stern_rad)) {
        std::fprintf(stderr, "lockstep_twin: step %llu answered twice with different planes\n",
                     static_cast<unsigned long long>(c.step));
        return kTimedOut;
      }
    }
  }
  for (const auto& [step, planes] : by_step) print_step(step, planes.first, planes.second);
  if (by_step.size() < steps) {
    std::fprintf(stderr, "lockstep_twin: %zu of %llu steps recorded in %.0f s\n", by_step.size(),
                 static_cast<unsigned long long>(steps), timeout_s);
    return kTimedOut;
  }
  return kOk;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lockstep_twin: one case in batch and over DDS, plane histories bit for bit"};
  dive::node::CommonOptions common;
  dive::test_program::add_options(app, common);
  std::uint64_t steps = 0;
  double target_m = 0.0, timeout_s = 120.0;
  std::optional<double> disturbance;
  std::optional<std::uint64_t> seed;
  auto* batch_cmd = app.add_subcommand("batch", "Fly the case in-process and print its plane history");
  batch_cmd->add_option("--steps", steps, "Plant steps")->required();
  batch_cmd->add_option("--target-m", target_m, "Target depth of the DepthReference (m)")->required();
  batch_cmd->add_option("--disturbance", disturbance, "As dive-plant --disturbance");
  batch_cmd->add_option("--seed", seed, "As dive-plant --seed");
  auto* record_cmd = app.add_subcommand("record", "Record a DDS run's plane history");
  record_cmd->add_option("--steps", steps, "Plant steps")->required();
  record_cmd->add_option("--timeout-s", timeout_s, "Discovery and recording timeout")->check(CLI::PositiveNumber);
  if (const auto rc = dive::test_program::parse(app, common, argc, argv, kUsage)) return *rc;
  try {
    if (*batch_cmd) return batch(common.config_dir, steps, target_m, disturbance, seed);
    return record(common, steps, timeout_s);
  } catch (const dive::config::ConfigError& e) {
    std::fprintf(stderr, "lockstep_twin: %s\n", e.what());
    return kUsage;
  }
}
