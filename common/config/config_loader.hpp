#pragma once
// The one place that turns config/*.yaml into the core's parameter structs, validated.
#include <string>

#include "config/param_reader.hpp"
#include "sim/closed_loop.hpp"

namespace dive::config {

// Reads <dir>/plant.yaml (plant, disturbance) and <dir>/autopilot.yaml (autopilot, command_generator)
// over the built-in defaults. Missing files mean defaults; bad values throw ConfigError.
sim::SimConfig load_sim_config(const std::string& config_dir);

void read_plant(ParamReader r, model::PlantParams& p);
void read_disturbance(ParamReader r, model::DisturbanceParams& d);
void read_autopilot(ParamReader r, control::L1Params& a, double& uncertainty_au);
void read_command_generator(ParamReader r, control::CommandGeneratorParams& c);
void read_measurement_filter(ParamReader r, control::MeasurementFilterParams& f);
// autopilot.yaml `estimator:` (SI in the file: m, deg, m/s; the estimator's ft and rad out).
void read_estimator(ParamReader r, control::StateEstimatorParams& e);

// Runs the structs' own validate() and throws ConfigError naming the section.
void validate(const sim::SimConfig& cfg);

}  // namespace dive::config
