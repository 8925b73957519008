#include "node/cli_options.hpp"

#include <spdlog/spdlog.h>

namespace dive::node {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id")->envname("DIVE_DOMAIN")->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--vehicle", o.vehicle_id, "Vehicle id (DDS key)")->envname("DIVE_VEHICLE_ID")->capture_default_str();
  app.add_option("--config", o.config_dir, "Config directory")->envname("DIVE_CONFIG")->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error")
      ->envname("DIVE_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

void apply_logging(const CommonOptions& o) { spdlog::set_level(spdlog::level::from_str(o.log_level)); }

}  // namespace dive::node
