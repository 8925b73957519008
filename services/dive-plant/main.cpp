// dive-plant: the vehicle emulator on DDS (model::World behind PlantNode, see plant_node.hpp).
// main is wiring: options over services.yaml, configuration (a bad key exits 2), run until signalled.
#include <spdlog/spdlog.h>

#include "node/realtime.hpp"
#include "plant_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dive-plant: dive-plane vehicle emulator on DDS"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  std::string mode, environment_file;
  std::optional<double> rate_hz, multiplier, disturbance, initial_depth_m;
  std::optional<std::uint64_t> seed;
  std::uint64_t max_steps = 0;
  std::vector<double> hold_at_s;
  app.add_option("--mode", mode, "realtime | lockstep (default from services.yaml)")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  app.add_option("--rate-hz", rate_hz, "Step rate")
      ->check(CLI::Range(dive::node::kPlantRateMinHz, dive::node::kPlantRateMaxHz));
  app.add_option("--time-multiplier", multiplier, "Realtime: simulated s per wall s")
      ->check(CLI::Range(dive::node::kTimeMultiplierMin, dive::node::kTimeMultiplierMax));
  app.add_option("--disturbance", disturbance, "Disturbance scale (Table 5: 1, 5, 10)")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--seed", seed, "Disturbance seed");
  app.add_option("--initial-depth-m", initial_depth_m, "Depth at start")->check(CLI::Range(0.0, 1000.0));
  app.add_option("--max-steps", max_steps, "Stop once every vehicle made this many steps (0 = run until signalled)");
  app.add_option("--environment", environment_file, "Gust steps and sensor model (YAML, see config/profiles)")
      ->check(CLI::ExistingFile);
  app.add_option("--hold-at-s", hold_at_s,
                 "Lockstep, one vehicle: hold after the state at each of these simulated times is answered, until "
                 "SIGUSR1 (the soak runner's hold points; comma-separated)")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 1e9));
  bool wait_for_recorder = false;
  app.add_flag("--wait-for-recorder", wait_for_recorder,
               "Publish the first state only once dive-record is matched, or after services.yaml recorder.match_timeout_s "
               "(a soak's recording then holds every state)");
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "plant", "dive-plant")) return rc;
  try {
    auto sim_cfg = dive::config::load_sim_config(common.config_dir);
    const auto service_config = dive::node::load_service_config(common.config_dir);
    auto svc = service_config.plant;
    if (!mode.empty()) svc.mode = mode;
    if (!hold_at_s.empty() && (svc.mode != "lockstep" || common.vehicle_ids.size() != 1)) {
      spdlog::error("dive-plant: --hold-at-s needs --mode lockstep and one vehicle");
      return 2;
    }
    svc.rate_hz = rate_hz.value_or(svc.rate_hz);
    svc.time_multiplier = multiplier.value_or(svc.time_multiplier);
    svc.initial_depth_m = initial_depth_m.value_or(svc.initial_depth_m);
    sim_cfg.disturbance.scale = disturbance.value_or(sim_cfg.disturbance.scale);
    sim_cfg.disturbance.seed = seed.value_or(sim_cfg.disturbance.seed);
    const auto environment =
        environment_file.empty() ? dive::config::EnvironmentConfig{} : dive::config::load_environment(environment_file);
    dive::plant::PlantNode node(common, sim_cfg, svc, environment, hold_at_s, service_config.wire);
    if (const int rc = dive::node::enter_realtime(common, "plant", "dive-plant")) return rc;
    if (wait_for_recorder) node.wait_for_recorder(service_config.recorder.match_timeout_s);
    node.run(max_steps);
  } catch (const dive::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-plant: {}", e.what());
    return 1;
  }
  return 0;
}
