#pragma once
#include <string>

#include "control/backup_controller.hpp"
#include "supervision/supervisor.hpp"

namespace dive::config {

struct WatchdogConfig {
  supervision::SupervisorParams supervisor;
  control::BackupParams backup;
};

// Reads <dir>/watchdog.yaml over the defaults; throws ConfigError naming the key.
WatchdogConfig load_watchdog_config(const std::string& config_dir);

}  // namespace dive::config
