// dive-watchdog: supervises the autopilot and arbitrates the planes (see watchdog_node.hpp).
// main is wiring: options, configuration (a bad key exits 2), the node, run until signalled.
#include <spdlog/spdlog.h>

#include "config/config_loader.hpp"
#include "config/watchdog_config.hpp"
#include "node/cli_options.hpp"
#include "node/realtime.hpp"
#include "node/service_config.hpp"
#include "watchdog_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dive-watchdog: supervisor and backup controller for the dive-plane autopilot"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  bool wait_for_recorder = false;
  app.add_flag("--wait-for-recorder", wait_for_recorder,
               "Write nothing until dive-record is matched on every writer, or for services.yaml "
               "recorder.match_timeout_s (a soak's recording then holds every sample a restarted watchdog writes)");
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "watchdog", "dive-watchdog")) return rc;
  try {
    const auto sim_cfg = dive::config::load_sim_config(common.config_dir);
    const auto svc = dive::node::load_service_config(common.config_dir);
    const auto wd = dive::config::load_watchdog_config(common.config_dir);
    dive::watchdog::WatchdogNode node(common, sim_cfg, svc, wd);
    if (const int rc = dive::node::enter_realtime(common, "watchdog", "dive-watchdog")) return rc;
    if (wait_for_recorder) node.wait_for_recorder(svc.recorder.match_timeout_s);
    node.run();
  } catch (const dive::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-watchdog: {}", e.what());
    return 1;
  }
  return 0;
}
