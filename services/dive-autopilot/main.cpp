// dive-autopilot: the L1 adaptive law on DDS (control::DepthAutopilot, the object dive-sim flies,
// behind AutopilotNode). main is wiring: options, configuration (a bad key exits 2), run until signalled.
#include <spdlog/spdlog.h>

#include "autopilot_node.hpp"
#include "config/config_loader.hpp"
#include "node/cli_options.hpp"
#include "node/realtime.hpp"
#include "node/service_config.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dive-autopilot: L1 adaptive dive-plane autopilot on DDS"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  std::string source_id = "l1";
  app.add_option("--source-id", source_id, "Source id stamped on commands")->capture_default_str();
  bool wait_for_recorder = false;
  app.add_flag("--wait-for-recorder", wait_for_recorder,
               "Answer no state until dive-record is matched on the command and status writers, or for services.yaml "
               "recorder.match_timeout_s (a soak's recording then holds every sample a restarted autopilot writes)");
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "autopilot", "dive-autopilot")) return rc;
  try {
    const auto sim_cfg = dive::config::load_sim_config(common.config_dir);
    const auto cfg = dive::node::load_service_config(common.config_dir);
    dive::autopilot::AutopilotNode node(common, source_id, sim_cfg, cfg.autopilot,
                                        dive::node::stamp_limits(cfg.wire.max_clock_skew_s));
    if (const int rc = dive::node::enter_realtime(common, "autopilot", "dive-autopilot")) return rc;
    if (wait_for_recorder) node.wait_for_recorder(cfg.recorder.match_timeout_s);
    node.run();
  } catch (const dive::config::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-autopilot: {}", e.what());
    return 1;
  }
  return 0;
}
