#pragma once
// Options every program takes: --domain, --vehicle, --config, --log-level (also from environment).
#include <CLI/CLI.hpp>
#include <string>

namespace dive::node {

struct CommonOptions {
  int domain = 0;                // DIVE_DOMAIN
  std::string vehicle_id = "sub1";  // DIVE_VEHICLE_ID
  std::string config_dir = "config";  // DIVE_CONFIG
  std::string log_level = "info";     // DIVE_LOG_LEVEL
};

void add_common_options(CLI::App& app, CommonOptions& o);
// Applies the log level to spdlog's default logger (after parsing).
void apply_logging(const CommonOptions& o);

}  // namespace dive::node
