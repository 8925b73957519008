#pragma once
// The scripted environment of a soak run (gust steps, sensor noise and dropouts), read from the
// file dive-plant gets with --environment (dive-soak writes it from the profile's `gusts` and
// `sensor` sections). SI in the file (m, N, N m; angles in deg); model units (ft, lbf, rad) out.
#include <string>
#include <vector>

#include "config/param_reader.hpp"
#include "model/environment.hpp"

namespace dive::config {

struct EnvironmentConfig {
  std::vector<model::GustStep> gusts;
  model::SensorParams sensor;
};

// The `sensor` mapping (SI, angles in deg) into model units; also read from a soak profile
// (dive-sim robustness). Throws ConfigError naming the file and key.
void read_sensor(ParamReader s, model::SensorParams& sensor);

// Throws ConfigError naming the file and key for a bad or unknown entry.
EnvironmentConfig load_environment(const std::string& path);

}  // namespace dive::config
