#pragma once
// A configuration problem (a bad key, a bad credential): what() names the file and the reason, and
// programs exit 2 on it. Header-only so that every layer (config, DDS security) can throw it.
#include <stdexcept>

namespace dive::config {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace dive::config
